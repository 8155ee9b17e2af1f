// The browser's 3-D view (src/view/ViewerPage.cpp, viewer.js): the JSON a view carries, the
// page's self-containment, and a real browser drawing `osclab view`'s page: a pinned frame puts
// the tip marker where the gather file says the tip was.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "shell/Shell.h"
#include "support/Browser.h"
#include "support/Fixtures.h"
#include "support/RunCommand.h"
#include "support/TempDir.h"
#include "view/ViewerPage.h"

namespace osclab {
namespace {

namespace fs = std::filesystem;
using testing::attribute;
using testing::kitModelPath;
using testing::numbersIn;

// A gathered goto through the middle of the workspace (the arm moving at t = 1 s).
std::string gatheredGoto(const std::string& dir, const std::string& name = "run") {
    std::ostringstream out;
    Shell shell(loadModelFile(kitModelPath()), out, dir);
    for (const std::string& line :
         {std::string("torqlim off"), std::string("setq 0 -45 160 0 45 0"), std::string("hold"),
          "startgather " + name + ".csv 200", std::string("goto 0.5 0.2 0.3 0 1 0 0"),
          std::string("wait 2"), std::string("stopgather")})
        shell.execute(line);
    return dir + "/" + name + ".csv";
}

view::View viewOf(const std::vector<std::string>& files) {
    const RobotModel model = loadModelFile(kitModelPath());
    view::View v;
    v.id = "test";
    v.title = "test";
    for (const std::string& f : files) v.runs.push_back(view::viewRun(model, GatherFile(f), f));
    return v;
}

// three.js goes into every page with its licence (MIT asks it of every copy; Debian's minified
// file has none of its own).
TEST(ViewerPage, InlinesThreeJsWithItsLicence) {
    const std::string page =
        view::viewerPage("t", {viewOf({gatheredGoto(testing::tempDir("viewer_licence"))})});
    const std::size_t licence =
        page.find("three.js, Copyright (c) 2010-2017 three.js authors. MIT");
    ASSERT_NE(licence, std::string::npos);
    EXPECT_LT(licence, page.find("THREE")) << "before the library it covers";
}

TEST(ViewerPage, JsonCarriesEveryFrameRounded) {
    const std::string file = gatheredGoto(testing::tempDir("viewer_json"));
    const view::View v = viewOf({file});
    const nlohmann::json j = nlohmann::json::parse(view::viewJson(v));
    const view::ViewRun& run = v.runs[0];
    const nlohmann::json& r = j["runs"][0];
    const std::size_t n = run.frames();
    ASSERT_EQ(r["t"].size(), n);
    EXPECT_EQ(r["links"].size(), n);
    EXPECT_EQ(r["joint_axis"].size(), n);
    EXPECT_EQ(r["tip"].size(), 3 * n);
    EXPECT_EQ(r["quat_d"].size(), 4 * n);
    EXPECT_EQ(r["fallback"].size(), n);
    EXPECT_EQ(r["joints"], 6);
    EXPECT_TRUE(r["desired"].get<bool>());
    for (std::size_t k = 0; k < n; ++k)
        for (int i = 0; i < 3; ++i) {
            EXPECT_NEAR(r["tip"][3 * k + i].get<double>(), run.arm[k].p_WO[i], 5e-6 + 1e-15);
            EXPECT_NEAR(r["links"][k][i + 3].get<double>(), run.arm[k].links[1][i], 5e-5 + 1e-15);
        }
    EXPECT_LE(j["floor"].get<double>(), 0.0);
    EXPECT_EQ(j["layout"], "side");
}

// A label cannot end the page's script early, and bad ids or empty views are refused.
TEST(ViewerPage, ElementsAreSafeAndBadViewsRefused) {
    view::View v = viewOf({gatheredGoto(testing::tempDir("viewer_safe"))});
    v.runs[0].label = "a </script><b>x";
    const std::string html = view::viewHtml(v);
    EXPECT_EQ(html.find("</script><b>"), std::string::npos);
    EXPECT_EQ(html.find("</script>"), html.rfind("</script>")) << "one closing tag: its own";
    v.id = "a b";
    EXPECT_THROW(view::viewJson(v), view::ViewError);
    v.id = "ok";
    v.runs.clear();
    EXPECT_THROW(view::viewJson(v), view::ViewError);
}

// The page inlines three.js and the viewer: it loads nothing (the browser tests run with every
// host name unresolvable). Without three.js the error names the file and the package.
TEST(ViewerPage, PageIsSelfContainedAndThreeJsIsRequired) {
    const std::string page =
        view::viewerPage("t", {viewOf({gatheredGoto(testing::tempDir("viewer_page"))})});
    EXPECT_NE(page.find("REVISION"), std::string::npos) << "three.js inlined";
    EXPECT_NE(page.find("osclab-view"), std::string::npos);
    EXPECT_EQ(page.find("<script src"), std::string::npos);
    EXPECT_EQ(page.find("<link"), std::string::npos);
    EXPECT_EQ(page.find("<img"), std::string::npos);
    const char* was = std::getenv("OSCLAB_THREE_JS");
    const std::string saved = was ? was : "";
    setenv("OSCLAB_THREE_JS", "/nonexistent/three.min.js", 1);
    try {
        view::viewerScripts();
        ADD_FAILURE() << "no throw";
    } catch (const view::ViewError& e) {
        EXPECT_NE(std::string(e.what()).find("/nonexistent/three.min.js"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("libjs-three"), std::string::npos);
    }
    if (was)
        setenv("OSCLAB_THREE_JS", saved.c_str(), 1);
    else
        unsetenv("OSCLAB_THREE_JS");
}

// The whole path through a real browser: `osclab view` writes the page, chromium draws it with
// the frame at t = 1 s pinned, and the tip marker lies where the gather file's row says, in the
// marker's colour at the pixel it projects to.
// A title or run label with "<!--<script>" (or "</script>", "&") cannot end the data's element:
// the page's JSON has no '<', '>' or '&' of its own, reads back as the same text, and a browser
// draws the page (it came up blank when the title swallowed the document).
TEST(ViewerPageInBrowser, HostileTitlesAndNamesDrawThePage) {
    const std::string dir = testing::tempDir("viewer_hostile");
    const std::string hostile = "<!--<script>&</script>";
    const std::string file = gatheredGoto(dir, "run");
    fs::copy_file(file, dir + "/" + hostile.substr(0, 4) + "x.csv");  // "<!--x.csv"
    fs::copy_file(file + ".json", dir + "/" + hostile.substr(0, 4) + "x.csv.json");
    view::View v = viewOf({file, dir + "/<!--x.csv"});
    v.title = hostile;
    v.runs[0].label = hostile;
    const std::string page = view::viewerPage(hostile, {v});
    const std::size_t at = page.find("<script type='application/json'>");
    ASSERT_NE(at, std::string::npos);
    const std::size_t from = at + std::string("<script type='application/json'>").size();
    const std::string json = page.substr(from, page.find("</script>", from) - from);
    EXPECT_EQ(json.find_first_of("<>&"), std::string::npos) << json.substr(0, 200);
    const nlohmann::json j = nlohmann::json::parse(json);
    EXPECT_EQ(j["title"], hostile);
    EXPECT_EQ(j["runs"][0]["label"], hostile);

    if (const std::string why = testing::browserUnavailable(); !why.empty()) GTEST_SKIP() << why;
    const fs::path html = fs::path(dir) / "hostile.html";
    const testing::CommandResult r =
        testing::runProgram(OSCLAB_BINARY, "view '" + file + "' '" + dir + "/<!--x.csv' --title '" +
                                               hostile + "' --out " + html.string());
    ASSERT_EQ(r.code, 0) << r.err;
    testing::expectViewsDrawn(testing::loadPage(html, "#t=1"), 1);
}

TEST(ViewerPageInBrowser, PinnedFrameShowsTheTipWhereTheGatherFileSays) {
    if (const std::string why = testing::browserUnavailable(); !why.empty()) GTEST_SKIP() << why;
    const std::string dir = testing::tempDir("viewer_browser");
    const std::string file = gatheredGoto(dir);
    const fs::path page = fs::path(dir) / "view.html";
    const testing::CommandResult r = testing::runOsclab("view " + file + " --out " + page.string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("wrote " + page.string()), std::string::npos);
    const std::string dom = testing::loadPage(page, "#t=1");
    testing::expectViewsDrawn(dom, 1);

    EXPECT_EQ(attribute(dom, "osclab-view", "data-time"), "1.000000");
    const std::vector<double> frame = numbersIn(attribute(dom, "osclab-view", "data-frames"));
    const std::vector<double> tip = numbersIn(attribute(dom, "osclab-view", "data-tip"));
    ASSERT_EQ(frame.size(), 1u);
    ASSERT_EQ(tip.size(), 3u);
    // The frame shown at t = 1 is the last one at or before it; its row in the file:
    const GatherFile g(file);
    const view::ViewRun run = view::viewRun(loadModelFile(kitModelPath()), g, "run");
    const std::size_t k = static_cast<std::size_t>(frame[0]);
    ASSERT_LT(k, run.frames());
    EXPECT_LE(run.t[k], 1.0 + 1e-9);
    if (k + 1 < run.frames()) {
        EXPECT_GT(run.t[k + 1], 1.0);
    }
    const GatherRow* row = nullptr;
    for (const GatherRow& x : g.rows())
        if (std::abs(x.t - g[0].t - run.t[k]) < 1e-9) row = &x;
    ASSERT_NE(row, nullptr);
    EXPECT_GT((row->p - g[0].p).norm(), 0.05) << "the arm has moved by t = 1 s";
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(tip[i], row->p[i], 2e-5) << "axis " << i;

    // The screenshot for the docs (OSCLAB_SCREENSHOTS=DIR keeps it).
    const fs::path png = fs::path(dir) / "view.png";
    EXPECT_TRUE(testing::screenshot(page, "#t=1", png, 1040, 760));
    if (const char* keep = std::getenv("OSCLAB_SCREENSHOTS"))
        fs::copy_file(png, fs::path(keep) / "view_gather.png",
                      fs::copy_options::overwrite_existing);
}

// Two files overlaid: both arms, both tips, one scene.
TEST(ViewerPageInBrowser, OverlaidRunsDrawBothTips) {
    if (const std::string why = testing::browserUnavailable(); !why.empty()) GTEST_SKIP() << why;
    const std::string dir = testing::tempDir("viewer_overlay");
    const std::string a = gatheredGoto(dir, "a"), b = gatheredGoto(dir, "b");
    const fs::path page = fs::path(dir) / "both.html";
    ASSERT_EQ(
        testing::runOsclab("view " + a + " " + b + " --layout overlay --out " + page.string()).code,
        0);
    const std::string dom = testing::loadPage(page, "#t=0.5");
    testing::expectViewsDrawn(dom, 1);
    EXPECT_EQ(numbersIn(attribute(dom, "osclab-view", "data-tip")).size(), 6u);
}

}  // namespace
}  // namespace osclab

namespace osclab {
namespace {

// The view runs in the runs' own time: a file gathered from t = 4 s pinned at #t=5 shows t = 5,
// and a time before its start is its start.
TEST(ViewerPageInBrowser, AViewRunsInTheRunsOwnTime) {
    if (const std::string why = testing::browserUnavailable(); !why.empty()) GTEST_SKIP() << why;
    const std::string dir = testing::tempDir("viewer_own_time");
    std::ofstream(dir + "/late.osc") << "setq 20 -30 150 10 40 -20\njhold\nwait 4\n"
                                        "startgather late.csv 100\njgoto 35 -40 150 10 40 -20\n"
                                        "wait 2\nstopgather\n";
    ASSERT_EQ(testing::runOsclab("run " + dir + "/late.osc --out " + dir).code, 0);
    const fs::path page = fs::path(dir) / "late.html";
    ASSERT_EQ(testing::runOsclab("view " + dir + "/late.csv --out " + page.string()).code, 0);
    EXPECT_EQ(attribute(testing::loadPage(page, "#t=5"), "osclab-view", "data-time"), "5.000000");
    EXPECT_EQ(attribute(testing::loadPage(page, "#t=1"), "osclab-view", "data-time"), "4.000000");
}

}  // namespace
}  // namespace osclab
