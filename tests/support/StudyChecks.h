#pragma once
// Checks shared by the study tests: figures that are real PNG and SVG files with something drawn,
// and reports that are self-contained.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace osclab::testing {

inline std::string readText(const std::filesystem::path& p) {
    std::stringstream s;
    s << std::ifstream(p).rdbuf();
    return s.str();
}

/// Every file exists, is larger than `min_bytes`, and is a PNG (by signature) or an SVG with a
/// drawn path.
inline void expectValidPlots(const std::vector<std::string>& plots, std::size_t min_bytes = 5000) {
    for (const std::string& p : plots) {
        ASSERT_TRUE(std::filesystem::exists(p)) << p;
        EXPECT_GT(std::filesystem::file_size(p), min_bytes) << p;
        if (p.size() > 4 && p.substr(p.size() - 4) == ".png") {
            std::ifstream f(p, std::ios::binary);
            std::string head(8, '\0');
            f.read(head.data(), 8);
            EXPECT_EQ(head, "\x89PNG\r\n\x1a\n") << p;
        } else {
            const std::string s = readText(p);
            EXPECT_NE(s.find("<svg"), std::string::npos) << p;
            EXPECT_NE(s.find("</svg>"), std::string::npos) << p;
            EXPECT_NE(s.find("<path"), std::string::npos) << p;
        }
    }
}

/// The number of inline SVG figures in an HTML report; it must not reference images.
inline std::size_t inlineSvgCount(const std::string& html) {
    EXPECT_EQ(html.find("<img"), std::string::npos);
    std::size_t n = 0;
    for (std::size_t at = html.find("<svg"); at != std::string::npos;
         at = html.find("<svg", at + 1))
        ++n;
    return n;
}

}  // namespace osclab::testing
