// `osclab view` as a program: the page it writes, the model it takes, and one line with exit 2
// for every bad input (exit 1 when the installation lacks three.js), never a partial page.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "support/Fixtures.h"
#include "support/RunCommand.h"
#include "support/TempDir.h"

namespace osclab::testing {
namespace {

namespace fs = std::filesystem;

// A short gathered run with `osclab run`, its sidecar naming the kit model.
std::string gathered(const std::string& dir) {
    std::ofstream(dir + "/s.osc") << "setq 10 -30 20 0 60 0\njhold\nstartgather g.csv 100\n"
                                     "jgoto 0 -30 20 0 60 0\nwait 0.5\nstopgather\n";
    const CommandResult r = runOsclab("run " + dir + "/s.osc --out " + dir);
    EXPECT_EQ(r.code, 0) << r.err;
    return dir + "/g.csv";
}

TEST(ViewCommand, WritesOnePageAndSaysSo) {
    const std::string dir = tempDir("viewcmd_ok");
    const std::string g = gathered(dir);
    const CommandResult r = runOsclab("view " + g + " --out " + dir + "/v.html");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err, "");
    EXPECT_NE(r.out.find("wrote " + dir + "/v.html"), std::string::npos) << r.out;
    const std::string page = readAll(dir + "/v.html");
    EXPECT_NE(page.find("</html>"), std::string::npos);
    EXPECT_NE(page.find("\"label\":\"g\""), std::string::npos) << "labelled by the file's name";
    EXPECT_FALSE(fs::exists(dir + "/v.html.part"));
}

struct BadView {
    const char* args;  // {G}: the gather file, {D}: the folder
    const char* says;
};

class ViewCommandBadInput : public ::testing::TestWithParam<BadView> {};

TEST_P(ViewCommandBadInput, OneLineExitTwo) {
    const std::string dir = tempDir("viewcmd_bad");
    const std::string g = gathered(dir);
    std::ofstream(dir + "/foreign.csv") << "a,b\n1,2\n";
    const std::string text = readAll(g);
    std::ofstream(dir + "/empty.csv") << text.substr(0, text.find('\n') + 1);  // the header alone
    // The second row's q1 made "nan".
    std::string nan_text = text;
    const std::size_t row2 = nan_text.find('\n', nan_text.find('\n') + 1) + 1;
    const std::size_t q1 = nan_text.find(',', row2) + 1;
    nan_text.replace(q1, nan_text.find(',', q1) - q1, "nan");
    std::ofstream(dir + "/nan.csv") << nan_text;
    std::string args = GetParam().args;
    for (std::size_t at; (at = args.find("{G}")) != std::string::npos;) args.replace(at, 3, g);
    for (std::size_t at; (at = args.find("{D}")) != std::string::npos;) args.replace(at, 3, dir);
    const CommandResult r = runOsclab("view " + args);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_EQ(lineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(GetParam().says), std::string::npos) << r.err;
    EXPECT_EQ(r.err.rfind("osclab view: ", 0), 0u) << r.err;
    EXPECT_FALSE(fs::exists(dir + "/v.html"));
}

INSTANTIATE_TEST_SUITE_P(
    Table, ViewCommandBadInput,
    ::testing::Values(BadView{"", "no gather file given"},
                      BadView{"{G} --bogus --out {D}/v.html", "unknown argument '--bogus'"},
                      BadView{"{D}/missing.csv --out {D}/v.html", "missing.csv"},
                      BadView{"{D}/foreign.csv --out {D}/v.html", "foreign.csv"},
                      BadView{"{G} --layout grid --out {D}/v.html", "--layout: 'grid'"},
                      BadView{"{G} --out {D}", "is a folder"},
                      BadView{"{G} --out", "--out: a value is missing"},
                      BadView{"{G} --model {D}/nope.yaml --out {D}/v.html", "nope.yaml"},
                      BadView{"{D}/empty.csv --out {D}/v.html", "there are no rows"},
                      BadView{"{D}/nan.csv --out {D}/v.html", "row 2 has a value that is not"}),
    [](const ::testing::TestParamInfo<BadView>& i) { return "Case" + std::to_string(i.index); });

// Without three.js the installation is at fault (exit 1), and a page written before stays whole.
TEST(ViewCommand, MissingThreeJsExitsOneAndKeepsTheOldPage) {
    const std::string dir = tempDir("viewcmd_three");
    const std::string g = gathered(dir);
    std::ofstream(dir + "/v.html") << "old page";
    const CommandResult r =
        runProgram("OSCLAB_THREE_JS=/nonexistent/three.min.js " + std::string(OSCLAB_BINARY),
                   "view " + g + " --out " + dir + "/v.html");
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(lineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("libjs-three"), std::string::npos) << r.err;
    EXPECT_EQ(readAll(dir + "/v.html"), "old page");
}

// A sidecar naming a model that is gone: one warning, and the kit PUMA draws the run.
TEST(ViewCommand, AMissingSidecarModelFallsBackWithAWarning) {
    const std::string dir = tempDir("viewcmd_sidecar");
    const std::string g = gathered(dir);
    std::ofstream(g + ".json") << R"({"model": "/gone/arm.yaml"})";
    const CommandResult r = runOsclab("view " + g + " --out " + dir + "/v.html");
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(lineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("/gone/arm.yaml"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("--model"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace osclab::testing
