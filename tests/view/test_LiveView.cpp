// The live view (src/view/LiveView.cpp) as a user starts it, `osclab run SCRIPT --viz`: under
// Xvfb the window shows the arm (a screenshot has the links' colour in it), the gather file is
// byte for byte the one written without --viz, and no visualizer process is left behind;
// without a display one line says so and the run goes on.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "model/ModelFile.h"
#include "support/Fixtures.h"
#include "support/RunCommand.h"
#include "support/TempDir.h"
#include "view/LiveView.h"

namespace osclab {
namespace {

namespace fs = std::filesystem;
using testing::readAll;

// A run of about 4 s (the live view paces it to real time), gathered.
std::string script(const std::string& dir) {
    std::ofstream(dir + "/s.osc") << "torqlim off\nsetq 0 -45 160 0 45 0\nhold\n"
                                     "startgather g.csv 100\ngoto 0.5 0.2 0.3 0 1 0 0\nwait 4\n"
                                     "stopgather\n";
    return dir + "/s.osc";
}

int lineCount(const std::string& s) {
    int n = 0;
    for (const char c : s) n += c == '\n';
    return n;
}

// The pixels of a binary PPM (P6, maxval 255) as RGB triples; empty when it is not one.
std::vector<unsigned char> ppmPixels(const std::string& path, int& width, int& height) {
    std::ifstream in(path, std::ios::binary);
    std::string magic;
    int maxval = 0;
    in >> magic;
    while (in >> std::ws && in.peek() == '#') in.ignore(1 << 20, '\n');  // a comment line
    in >> width >> height >> maxval;
    in.get();
    if (magic != "P6" || maxval != 255 || width <= 0 || height <= 0) return {};
    std::vector<unsigned char> px(static_cast<std::size_t>(width) * height * 3);
    in.read(reinterpret_cast<char*>(px.data()), static_cast<std::streamsize>(px.size()));
    return in ? px : std::vector<unsigned char>{};
}

TEST(LiveView, WithoutADisplayOneLineSaysSoAndTheRunGoesOn) {
    const std::string dir = testing::tempDir("live_nodisplay");
    const testing::CommandResult r =
        testing::runProgram("env -u DISPLAY " + std::string(OSCLAB_BINARY),
                            "run " + script(dir) + " --out " + dir + " --viz");
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err,
              "osclab run: --viz: no display (DISPLAY is not set); running without the live "
              "view\n");
    EXPECT_NE(readAll(dir + "/g.csv").find("\n4,"), std::string::npos) << "the run went on";

    const char* was = std::getenv("DISPLAY");
    const std::string saved = was ? was : "";
    setenv("DISPLAY", ":987", 1);  // no server there
    EXPECT_THROW(view::LiveView(loadModelFile(testing::kitModelPath())), view::ViewError);
    if (was)
        setenv("DISPLAY", saved.c_str(), 1);
    else
        unsetenv("DISPLAY");
}

TEST(LiveViewUnderXvfb, ShowsTheArmAndChangesNothingInTheRun) {
    // std::system: fixed probes and ImageMagick on this test's own temporary paths.
    if (std::system("command -v xvfb-run >/dev/null && command -v xwd >/dev/null && "
                    "command -v convert >/dev/null") != 0)
        GTEST_SKIP() << "xvfb-run, xwd or ImageMagick's convert is missing (bash scripts/setup.sh)";
    const std::string plain = testing::tempDir("live_plain"), viz = testing::tempDir("live_viz");
    ASSERT_EQ(testing::runOsclab("run " + script(plain) + " --out " + plain).code, 0);
    // The run with the window, a screenshot of the screen 2.5 s into it.
    std::ofstream(viz + "/shot.sh")
        << OSCLAB_BINARY << " run " << script(viz) << " --out " << viz << " --viz 2> " << viz
        << "/err.txt &\npid=$!\nsleep 2.5\nxwd -root -silent > " << viz << "/shot.xwd\n"
        << "wait $pid; echo $? > " << viz << "/rc.txt\n"
        << "sleep 0.5; pgrep -f simbody-visualizer | wc -l > " << viz << "/left.txt\n";
    const testing::CommandResult x = testing::runProgram(
        "timeout 120 xvfb-run -a -s '-screen 0 1024x768x24'", "bash " + viz + "/shot.sh");
    ASSERT_EQ(x.code, 0) << x.err;
    EXPECT_EQ(readAll(viz + "/rc.txt"), "0\n") << readAll(viz + "/err.txt");
    EXPECT_EQ(readAll(viz + "/err.txt"), "");
    EXPECT_EQ(readAll(viz + "/left.txt"), "0\n") << "a visualizer process outlived the run";
    ASSERT_EQ(std::system(("convert xwd:" + viz + "/shot.xwd " + viz + "/shot.png && convert " +
                           viz + "/shot.png " + viz + "/shot.ppm")
                              .c_str()),
              0);

    // The links are green (0.15, 0.75, 0.3), a hue nowhere else in the scene (sky, brown
    // ground, blue trail): count the pixels of that hue.
    int w = 0, h = 0, green = 0, distinct = 0;
    const std::vector<unsigned char> px = ppmPixels(viz + "/shot.ppm", w, h);
    ASSERT_FALSE(px.empty());
    std::vector<bool> seen(4096);
    for (std::size_t i = 0; i + 2 < px.size(); i += 3) {
        const int r = px[i], g = px[i + 1], b = px[i + 2];
        green += g > 90 && g > r + 50 && g > b + 40;
        const int key = (r >> 4) << 8 | (g >> 4) << 4 | (b >> 4);
        if (!seen[key]) ++distinct;
        seen[key] = true;
    }
    EXPECT_GT(green, 300) << "no arm in the window";
    EXPECT_GT(distinct, 50) << "a blank window";
    if (const char* keep = std::getenv("OSCLAB_SCREENSHOTS"))
        fs::copy_file(viz + "/shot.png", fs::path(keep) / "live_view.png",
                      fs::copy_options::overwrite_existing);

    // Watching changes nothing: the same bytes in the gather file and its sidecar.
    EXPECT_EQ(readAll(viz + "/g.csv"), readAll(plain + "/g.csv"));
    EXPECT_EQ(readAll(viz + "/g.csv.json"), readAll(plain + "/g.csv.json"));
    EXPECT_GT(lineCount(readAll(plain + "/g.csv")), 400);
}

}  // namespace
}  // namespace osclab
