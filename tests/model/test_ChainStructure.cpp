// The arm's structure without Simbody (model/ChainStructure.h): its joints' axes and origins in
// their bodies are the very doubles of the mobilizer frames the Plant builds with Simbody, and
// its bodies those the Plant moves, for every model the project ships (DH, modified DH, URDF
// joint frames) and with a payload's tool body.
#include <gtest/gtest.h>

#include <filesystem>

#include "model/ChainStructure.h"
#include "model/ModelFile.h"
#include "model/ModelPerturbation.h"
#include "model/Plant.h"

namespace osclab {
namespace {

void expectSameDoubles(const Eigen::Vector3d& a, const SimTK::Vec3& b, const std::string& what) {
    for (int r = 0; r < 3; ++r) EXPECT_EQ(a[r], b[r]) << what << " [" << r << "]";
}

TEST(ChainStructure, IsThePlantsStructureBitForBit) {
    std::vector<RobotModel> models;
    for (const auto& f : std::filesystem::directory_iterator(dataDirectory() + "/models"))
        if (f.path().extension() == ".yaml") models.push_back(loadModelFile(f.path().string()));
    ASSERT_GE(models.size(), 5u);
    models.push_back(withPayload(models.front(), 2.0, Eigen::Vector3d(0.01, 0.02, 0.05)));
    // A slider, with an axis of length 2 and a tilted one (normalized as Simbody does).
    RobotModel slider = loadModelFile(dataDirectory() + "/models/fr3.yaml");
    ASSERT_EQ(slider.geometry, Geometry::JointFrames);
    slider.joints[2].frame.type = JointType::Prismatic;
    slider.joints[2].frame.axis = Eigen::Vector3d(0, 0, 2);
    slider.joints[4].frame.axis = Eigen::Vector3d(0.3, -0.2, 0.9);
    slider.name = "fr3 with a slider";
    models.push_back(slider);
    int slides = 0, dh = 0, frames = 0;
    for (const RobotModel& m : models) {
        const Plant plant(m);
        const ChainStructure& s = plant.structure();
        ASSERT_EQ(s.dof(), plant.dof()) << m.name;
        (m.geometry == Geometry::Dh ? dh : frames) += 1;
        for (int i = 0; i < s.dof(); ++i) {
            const SimTK::Transform& X_BM = plant.jointFrameInBody(i);
            const std::string what = m.name + " joint " + std::to_string(i + 1);
            EXPECT_EQ(s.isPrismatic(i), plant.isPrismatic(i)) << what;
            slides += s.isPrismatic(i);
            expectSameDoubles(s.axisInBody(i), s.isPrismatic(i) ? X_BM.R().x() : X_BM.R().z(),
                              what + " axis");
            expectSameDoubles(s.originInBody(i), X_BM.p(), what + " origin");
        }
        ASSERT_EQ(s.bodies().size(), plant.dynamicBodies().size()) << m.name;
        for (std::size_t k = 0; k < s.bodies().size(); ++k)
            EXPECT_EQ(s.bodies()[k].joint, plant.dynamicBodies()[k].joint) << m.name;
        // The links' mass properties are the realized ones, the tool's the model's.
        for (int i = 0; i < s.dof(); ++i)
            EXPECT_EQ(s.bodies()[static_cast<std::size_t>(i)].mass_properties.inertia_com,
                      s.realized().link[static_cast<std::size_t>(i)].inertia_com);
        EXPECT_EQ(s.M_add(), plant.M_add()) << m.name;
    }
    EXPECT_GT(dh, 0);
    EXPECT_GT(slides, 0);
    EXPECT_GT(frames, 0);
}

TEST(ChainStructure, ARefusedModelSaysWhy) {
    RobotModel m = loadModelFile(defaultModelPath());
    m.joints.clear();
    try {
        const ChainStructure s(m);
        ADD_FAILURE() << "accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_STREQ(e.what(), "ChainStructure: the model has no joints");
    }
}

}  // namespace
}  // namespace osclab
