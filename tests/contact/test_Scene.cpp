// Scene files: the shipped scenes load, each bad value is one line naming the file, line and key,
// and the surfaces' geometry (signed distance, normals) is right.
#include <gtest/gtest.h>

#include "contact/Scene.h"
#include "model/ModelFile.h"

namespace osclab::testing {
namespace {

std::string errorOf(const std::string& text) {
    try {
        parseScene(text, "s.yaml");
    } catch (const ModelError& e) {
        return e.what();
    }
    return "(no error)";
}

TEST(Scene, TheShippedScenesLoad) {
    for (const char* name : {"table", "tilted", "box", "corner"}) {
        const Scene s = loadScene(dataDirectory() + "/scenes/" + name + ".yaml");
        EXPECT_EQ(s.name, name);
        EXPECT_FALSE(s.empty());
        EXPECT_EQ(s.tool.radius, 0.01);
        EXPECT_EQ(s.tool.ring, 0.0);
        EXPECT_EQ(s.tool.offset, 0.0);
    }
    const Scene disc = loadScene(dataDirectory() + "/scenes/disc.yaml");
    EXPECT_EQ(disc.tool.radius, 0.005);
    EXPECT_EQ(disc.tool.ring, 0.03);
    EXPECT_EQ(disc.tool.count, 3);
    const Scene tilted = loadScene(dataDirectory() + "/scenes/tilted.yaml");
    EXPECT_NEAR(tilted.surfaces[0].normal.norm(), 1.0, 1e-15);
    EXPECT_NEAR(std::acos(tilted.surfaces[0].normal.z()), 15 * M_PI / 180, 1e-6);
}

TEST(Scene, EachBadValueIsOneLineNamingItsKey) {
    const std::string ok = "surfaces:\n  - {name: t, type: table, height: 0.1}\n";
    EXPECT_NO_THROW(parseScene(ok, "s.yaml"));
    const std::pair<std::string, std::string> cases[] = {
        {"surfaces:\n  - {name: t, type: tabel}\n", "s.yaml:2: surfaces[0].type: unknown"},
        {"surfaces:\n  - {name: t, type: table, stiffness: -1}\n",
         "surfaces[0].stiffness: must be in (1000, 1e+12] Pa, got -1"},
        {"surfaces:\n  - {name: t, type: table, mu_static: 0.1, mu_dynamic: 0.3}\n",
         "mu_static (0.100000) must be >= mu_dynamic"},
        {"surfaces:\n  - {name: t, type: plane, point: [0, 0, 0], normal: [0, 0, 0]}\n",
         "surfaces[0].normal: must not be the zero vector"},
        {"surfaces:\n  - {name: t, type: plane, normal: [0, 0, 1]}\n",
         "surfaces[0].point: missing key"},
        {"surfaces:\n  - {name: t, type: table, half: [1, 1, 1]}\n",
         "surfaces[0].half: is not a key of a table"},
        {"surfaces:\n  - {name: b, type: box, center: [0, 0, 0], half: [0.1, 0, 0.1]}\n",
         "each half-size must be >= 1e-4 m"},
        {"surfaces:\n  - {name: t, type: table}\n  - {name: t, type: table}\n",
         "duplicate surface name 't'"},
        {"tool: {radius: 0}\nsurfaces:\n  - {name: t, type: table}\n",
         "tool.radius: must be in (0.0001, 0.5] m, got 0"},
        {"tool: {ring: 0.6}\nsurfaces:\n  - {name: t, type: table}\n",
         "tool.ring: must be in [0, 0.5] m, got 0.6"},
        {"tool: {ring: 0.03, count: 2}\nsurfaces:\n  - {name: t, type: table}\n",
         "tool.count: must be in [3, 12] spheres, got 2"},
        {"tool: {ring: 0.03, count: 3.5}\nsurfaces:\n  - {name: t, type: table}\n",
         "tool.count: expected a whole number of spheres"},
        {"tool: {offset: -0.7}\nsurfaces:\n  - {name: t, type: table}\n",
         "tool.offset: must be in [-0.5, 0.5] m, got -0.7"},
        {"surfaces: []\n", "expected a list of at least one surface"},
        {"surface:\n  - {name: t, type: table}\n", "surface: unknown key"},
        {"surfaces:\n  - {name: t, type: table, height: nan}\n", "must be finite"},
    };
    for (const auto& [text, expected] : cases) {
        const std::string e = errorOf(text);
        EXPECT_NE(e.find(expected), std::string::npos) << e;
        EXPECT_EQ(e.find('\n'), std::string::npos) << e;
    }
}

TEST(Scene, SignedDistancesAndNormals) {
    Surface box;
    box.kind = SurfaceKind::Box;
    box.center = {1, 0, 0};
    box.half = {0.1, 0.2, 0.3};
    EXPECT_NEAR(box.signedDistance({1.5, 0, 0}), 0.4, 1e-15);
    EXPECT_NEAR(box.signedDistance({1, 0, 0.1}), -0.1, 1e-15);
    EXPECT_NEAR(box.signedDistance({1.4, 0.6, 0}), 0.5, 1e-15);  // from the edge: 3-4-5
    EXPECT_TRUE(box.outwardNormal({1, 0, 0.25}).isApprox(Eigen::Vector3d::UnitZ()));
    EXPECT_TRUE(box.outwardNormal({1.4, 0.6, 0}).isApprox(Eigen::Vector3d(0.6, 0.8, 0)));
    Surface plane;
    plane.kind = SurfaceKind::Plane;
    plane.point = {0, 0, 1};
    plane.normal = Eigen::Vector3d(0, 1, 1).normalized();
    EXPECT_NEAR(plane.signedDistance({0, 1, 2}), std::sqrt(2.0), 1e-15);
    Surface table;
    table.height = 0.3;
    EXPECT_NEAR(table.signedDistance({5, 5, 0.1}), -0.2, 1e-15);
}

}  // namespace
}  // namespace osclab::testing
