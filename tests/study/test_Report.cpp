// The studies' tables as CSV: RFC 4180, so that a header or cell with a comma stays one field
// (pandas, numpy and the tests read them back).
#include <gtest/gtest.h>

#include "study/Report.h"
#include "support/Claims.h"

namespace osclab::testing {
namespace {

TEST(ReportTable, CsvQuotesTheFieldsThatHoldCommasOrQuotes) {
    report::Table t;
    t.header = {"run", "joint path, integral of |dq/dt| (rad)", "say \"hi\""};
    t.rows = {{"ntrack + feed-forward", "3.62", "a, b"}, {"goto", "0.25", "plain"}};
    EXPECT_EQ(t.csv(),
              "run,\"joint path, integral of |dq/dt| (rad)\",\"say \"\"hi\"\"\"\n"
              "ntrack + feed-forward,3.62,\"a, b\"\n"
              "goto,0.25,plain\n");
    // Read back by the tests' own reader: the same fields.
    const std::string csv = t.csv();
    const std::string first = csv.substr(0, csv.find('\n'));
    EXPECT_EQ(csvFields(first), t.header);
    const std::size_t second_start = csv.find('\n') + 1;
    EXPECT_EQ(csvFields(csv.substr(second_start, csv.find('\n', second_start) - second_start)),
              t.rows[0]);
}

}  // namespace
}  // namespace osclab::testing
