#pragma once
// A real browser for the tests of the 3-D view: Debian's chromium, headless, WebGL through
// SwiftShader. A page is loaded from its file with a URL hash (#t=SECONDS pins the views), and
// the DOM after its scripts ran is returned: the viewer records what it drew in data- attributes
// (src/view/viewer.js). Tests skip, saying why, only when the browser cannot start.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <regex>
#include <string>
#include <vector>

#include "support/Fixtures.h"
#include "support/RunCommand.h"

namespace osclab::testing {

/// $OSCLAB_CHROMIUM, else chromium on the PATH.
inline std::string chromiumProgram() {
    const char* env = std::getenv("OSCLAB_CHROMIUM");
    return env != nullptr && *env != '\0' ? env : "chromium";
}

/// The flags of every run: headless, WebGL through SwiftShader, no network at all (every host
/// name unresolvable: a page that needed one fails), a fresh profile (ctest runs tests in
/// parallel).
inline std::string chromiumFlags() {
    static int run = 0;
    const std::string profile = ::testing::TempDir() + "osclab_chromium_" +
                                std::to_string(getpid()) + "_" + std::to_string(++run);
    return "--headless=new --no-sandbox --enable-unsafe-swiftshader --no-first-run "
           "--disable-background-networking --disable-component-update --disable-sync "
           "--disable-default-apps --mute-audio --host-resolver-rules='MAP * ~NOTFOUND' "
           "--user-data-dir=" +
           profile;
}

/// Empty when the browser starts and renders a page; else why not.
inline std::string browserUnavailable() {
#ifdef OSCLAB_NO_BROWSER_TESTS
    return "the browser tests are off (-DOSCLAB_TEST_BROWSER=OFF)";
#endif
    static const std::string why = [] {
        const CommandResult r = runProgram("timeout 60 " + chromiumProgram(),
                                           chromiumFlags() + " --dump-dom about:blank");
        if (r.code == 0 && r.out.find("<html") != std::string::npos) return std::string();
        return "chromium cannot start (exit " + std::to_string(r.code) +
               "): " + r.err.substr(0, 300) + " (install Debian's chromium: bash scripts/setup.sh)";
    }();
    return why;
}

/// The DOM of `file` loaded with `hash` after its scripts ran (a virtual-time budget of
/// `budget_ms`); empty when the browser failed.
inline std::string loadPage(const std::filesystem::path& file, const std::string& hash,
                            int budget_ms = 10000) {
    const CommandResult r = runProgram(
        "timeout 120 " + chromiumProgram(),
        chromiumFlags() + " --virtual-time-budget=" + std::to_string(budget_ms) +
            " --dump-dom 'file://" + std::filesystem::absolute(file).string() + hash + "'");
    return r.code == 0 ? r.out : std::string();
}

/// A screenshot of `file` at `width`×`height` into `png`; whether it was written.
inline bool screenshot(const std::filesystem::path& file, const std::string& hash,
                       const std::filesystem::path& png, int width, int height) {
    std::filesystem::remove(png);
    runProgram("timeout 120 " + chromiumProgram(),
               chromiumFlags() + " --virtual-time-budget=10000 --hide-scrollbars --window-size=" +
                   std::to_string(width) + "," + std::to_string(height) + " --screenshot='" +
                   std::filesystem::absolute(png).string() + "' 'file://" +
                   std::filesystem::absolute(file).string() + hash + "'");
    return std::filesystem::exists(png) && std::filesystem::file_size(png) > 1000;
}

/// One attribute of the element whose opening tag contains `marker` ("" when absent). The
/// viewer's attributes hold JSON, which the DOM dump escapes (&quot;) only inside quotes.
inline std::string attribute(const std::string& dom, const std::string& marker,
                             const std::string& name) {
    const std::size_t at = dom.find(marker);
    if (at == std::string::npos) return "";
    std::size_t open = dom.rfind('<', at);
    if (open == std::string::npos) open = 0;  // `dom` is the tag itself
    const std::size_t close = dom.find('>', at);
    const std::string tag = dom.substr(open, close - open);
    const std::size_t a = tag.find(" " + name + "=\"");
    if (a == std::string::npos) return "";
    const std::size_t from = a + name.size() + 3;
    return tag.substr(from, tag.find('"', from) - from);
}

/// The numbers in `text`, in order (a JSON array's, however nested).
inline std::vector<double> numbersIn(const std::string& text) {
    std::vector<double> v;
    static const std::regex number(R"(-?[0-9]+(\.[0-9]+)?([eE][-+]?[0-9]+)?)");
    for (std::sregex_iterator it(text.begin(), text.end(), number), end; it != end; ++it)
        v.push_back(std::stod(it->str()));
    return v;
}

/// Checks a page of `views` 3-D views as a browser drew it: no script error, every view ready,
/// drawn and showing arm pixels, every tip marker inside its canvas in the marker's colour.
inline void expectViewsDrawn(const std::string& dom, int views) {
    ASSERT_FALSE(dom.empty()) << "the browser failed on the page";
    // The page's own script records errors on <html> (its text names the attributes too).
    EXPECT_EQ(attribute(dom, "<html", "data-script-errors"), "");
    EXPECT_EQ(attribute(dom, "<html", "data-view-error"), "");
    EXPECT_EQ(attribute(dom, "<html", "data-views"), std::to_string(views));
    std::size_t at = 0;
    for (int v = 0; v < views; ++v) {
        at = dom.find("class=\"osclab-view\"", at + 1);
        ASSERT_NE(at, std::string::npos) << "view " << v;
        const std::string tag = dom.substr(at, dom.find('>', at) - at);
        EXPECT_EQ(attribute(tag, "osclab-view", "data-ready"), "1") << tag.substr(0, 200);
        EXPECT_GT(std::atoi(attribute(tag, "osclab-view", "data-arm-pixels").c_str()), 300)
            << "view " << v << " drew no arm";
        const std::vector<double> px = numbersIn(attribute(tag, "osclab-view", "data-tip-pixel"));
        const std::vector<double> rgb = numbersIn(attribute(tag, "osclab-view", "data-tip-rgb"));
        ASSERT_EQ(rgb.size(), px.size() / 2 * 3) << "a tip marker outside its canvas";
        for (std::size_t i = 0; i + 2 < rgb.size(); i += 3) {
            EXPECT_GT(rgb[i], 200) << "view " << v << " tip " << i / 3;
            EXPECT_LT(rgb[i + 1], 60) << "view " << v << " tip " << i / 3;
            EXPECT_GT(rgb[i + 2], 200) << "view " << v << " tip " << i / 3;
        }
    }
}

/// A study's report: its Markdown points to the views, its HTML carries one titled `title`,
/// and a browser draws all `views` of them with the frame at t = 1 s pinned (skipped, saying
/// why, when the browser cannot start).
inline void expectReportViewsDrawn(const std::string& report_md, const std::string& report_html,
                                   const std::string& title, int views) {
    EXPECT_NE(readAll(report_md).find("3-D view: "), std::string::npos);
    EXPECT_NE(readAll(report_html).find(title), std::string::npos);
    if (const std::string why = browserUnavailable(); !why.empty()) GTEST_SKIP() << why;
    expectViewsDrawn(loadPage(report_html, "#t=1", 20000), views);
}

}  // namespace osclab::testing
