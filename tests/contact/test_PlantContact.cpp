// Contact in the plant against closed forms (contact/ContactLaw.h): a sphere pressed into a
// half-space at rest follows Hertz's law, one sliding on it the friction law, the box's faces
// press as the half-space does, and a plant without a scene has no contact subsystem at all.
#include <gtest/gtest.h>

#include <fstream>

#include "contact/ContactLaw.h"
#include "model/ModelFile.h"
#include "model/Plant.h"
#include "support/TempDir.h"

namespace osclab::testing {
namespace {

// A gantry: three prismatic joints x, y, z carrying the tool; its tip is the sphere's centre.
std::string gantryPath() {
    static const std::string path = [] {
        const std::string p = tempDir("contact_gantry") + "/gantry.urdf";
        std::ofstream out(p);
        const auto link = [](const char* name) {
            return std::string("<link name='") + name +
                   "'><inertial><origin xyz='0 0 0'/><mass value='1'/><inertia ixx='0.01' "
                   "ixy='0' ixz='0' iyy='0.01' iyz='0' izz='0.01'/></inertial></link>\n";
        };
        const auto joint = [](const char* name, const char* parent, const char* child,
                              const char* axis) {
            return std::string("<joint name='") + name + "' type='prismatic'><parent link='" +
                   parent + "'/><child link='" + child + "'/><origin xyz='0 0 0'/><axis xyz='" +
                   axis + "'/><limit lower='-2' upper='2' effort='1000' velocity='10'/></joint>\n";
        };
        out << "<robot name='gantry'>\n<link name='base'/>\n"
            << link("lx") << link("ly") << link("lz") << joint("x", "base", "lx", "1 0 0")
            << joint("y", "lx", "ly", "0 1 0") << joint("z", "ly", "lz", "0 0 1") << "</robot>\n";
        return p;
    }();
    return path;
}

Scene tableScene(double stiffness, double mu_s = 0.4, double mu_d = 0.3, double mu_v = 0.0) {
    Scene scene;
    scene.tool.radius = 0.02;
    scene.tool.material.stiffness = 2e11;
    Surface table;
    table.name = "table";
    table.height = 0.0;
    table.material = {stiffness, 0.5, mu_s, mu_d, mu_v};
    scene.surfaces.push_back(table);
    return scene;
}

SimTK::State at(const Plant& plant, const Eigen::Vector3d& q, const Eigen::Vector3d& dq) {
    SimTK::State s = plant.makeState();
    plant.setJointState(s, q, dq);
    return s;
}

TEST(PlantContact, PressedAtRestTheNormalForceIsHertzsLaw) {
    for (double k : {1e6, 1e8, 1e10}) {
        const Scene scene = tableScene(k);
        const Plant plant(loadModelFile(gantryPath()), scene);
        const contact::PairLaw law =
            contact::pairLaw(scene.surfaces[0].material, toolMaterial(scene));
        for (double depth : {1e-6, 1e-5, 1e-4, 1e-3}) {
            const ContactReading r =
                plant.contact(at(plant, {0.1, 0.2, scene.tool.radius - depth}, {0, 0, 0}));
            ASSERT_EQ(r.contacts, 1) << "k " << k << " depth " << depth;
            const double f = contact::hertzForce(law, scene.tool.radius, depth);
            EXPECT_NEAR(r.wrench_T[2], f, 1e-9 * f) << "k " << k << " depth " << depth;
            EXPECT_NEAR(r.wrench_T[0], 0.0, 1e-12);
            EXPECT_NEAR(r.depth, depth, 1e-15);
            EXPECT_NEAR(r.normal.z(), 1.0, 1e-15);
            // The contact point is on the table, below the centre; the force passes through the
            // centre, so it has no moment about it.
            EXPECT_NEAR(r.point.x(), 0.1, 1e-12);
            EXPECT_NEAR(r.wrench_T.tail<3>().norm(), 0.0, 1e-9 * f);
        }
    }
    // And not touching: nothing.
    const Plant plant(loadModelFile(gantryPath()), tableScene(1e8));
    EXPECT_EQ(plant.contact(at(plant, {0, 0, 0.0201}, {0, 0, 0})).contacts, 0);
}

TEST(PlantContact, TheElasticEnergyIsThePotentialOfHertzsForce) {
    const Scene scene = tableScene(1e8);
    const Plant plant(loadModelFile(gantryPath()), scene);
    const contact::PairLaw law = contact::pairLaw(scene.surfaces[0].material, toolMaterial(scene));
    const double depth = 2e-4;
    const SimTK::State s = at(plant, {0, 0, scene.tool.radius - depth}, {0, 0, 0});
    const SimTK::State free = at(plant, {0, 0, scene.tool.radius + 0.01}, {0, 0, 0});
    // Gravity's potential is linear in z: the difference from a state above, less gravity's.
    // (Only the last link, 1 kg, moves with the z joint.)
    const double gravity = 9.81 * (scene.tool.radius - depth - (scene.tool.radius + 0.01));
    const double U = plant.potentialEnergy(s) - plant.potentialEnergy(free) - gravity;
    const double expected = contact::contactPotential(law, scene.tool.radius, depth);
    EXPECT_NEAR(U, expected, 1e-6 * expected);
}

TEST(PlantContact, SlidingTheTangentialForceIsTheFrictionLaw) {
    const Scene scene = tableScene(1e8, 0.5, 0.3, 0.2);
    const Plant plant(loadModelFile(gantryPath()), scene);
    const contact::PairLaw law = contact::pairLaw(scene.surfaces[0].material, toolMaterial(scene));
    const double depth = 1e-4;
    for (double v : {2e-4, 1e-3, 2.5e-3, 5e-3, 0.05, 0.3}) {
        const ContactReading r =
            plant.contact(at(plant, {0, 0, scene.tool.radius - depth}, {v, 0, 0}));
        ASSERT_EQ(r.contacts, 1);
        const double fn = r.wrench_T[2];
        EXPECT_NEAR(fn, contact::hertzForce(law, scene.tool.radius, depth), 1e-9 * fn);
        const double ft = contact::frictionForce(law, scene.transition_velocity, fn, v);
        EXPECT_NEAR(-r.wrench_T[0], ft, 1e-9 * fn) << "v " << v;  // opposing the slip
        EXPECT_NEAR(r.slip, v, 1e-12);
        // Friction at the contact point, a radius below the centre: a moment about it.
        EXPECT_NEAR(r.wrench_T[4], -scene.tool.radius * r.wrench_T[0],
                    depth * std::abs(r.wrench_T[0]))
            << "v " << v;
        // The contact does negative work on the sliding tool: P = f·v.
        EXPECT_NEAR(r.power, r.wrench_T[0] * v, 1e-12);
    }
}

TEST(PlantContact, ADepthRateAddsHuntCrossleyDissipation) {
    const Scene scene = tableScene(1e8);
    const Plant plant(loadModelFile(gantryPath()), scene);
    const contact::PairLaw law = contact::pairLaw(scene.surfaces[0].material, toolMaterial(scene));
    const double depth = 1e-4, rate = 0.1;  // moving down: the depth grows
    const ContactReading r =
        plant.contact(at(plant, {0, 0, scene.tool.radius - depth}, {0, 0, -rate}));
    const double f = contact::normalForce(law, scene.tool.radius, depth, rate);
    EXPECT_NEAR(r.wrench_T[2], f, 1e-9 * f);
    EXPECT_GT(f, contact::hertzForce(law, scene.tool.radius, depth));
}

TEST(PlantContact, ABoxsFacePressesAsAHalfSpaceAndItsOutsideDoesNot) {
    Scene scene = tableScene(1e8);
    scene.surfaces[0].kind = SurfaceKind::Box;
    scene.surfaces[0].center = {0.5, 0.0, -0.1};
    scene.surfaces[0].half = {0.2, 0.3, 0.1};  // top face at z = 0
    scene.surfaces[0].rotation =
        Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Plant plant(loadModelFile(gantryPath()), scene);
    const Plant table(loadModelFile(gantryPath()), tableScene(1e8));
    const double depth = 1e-4;
    const Eigen::Vector3d on_top{0.5, 0.05, scene.tool.radius - depth};
    const ContactReading box = plant.contact(at(plant, on_top, {0, 0, 0}));
    const ContactReading flat = table.contact(at(table, on_top, {0, 0, 0}));
    ASSERT_EQ(box.contacts, 1);
    EXPECT_NEAR(box.wrench_T[2], flat.wrench_T[2], 1e-9 * flat.wrench_T[2]);
    // Its side face: a sphere pressed sideways into it along the face's normal.
    const Eigen::Vector3d n_side = scene.surfaces[0].rotation * Eigen::Vector3d::UnitX();
    const Eigen::Vector3d side = scene.surfaces[0].center + n_side * (0.2 + 0.02 - depth);
    const ContactReading sideways = plant.contact(at(plant, side, {0, 0, 0}));
    ASSERT_EQ(sideways.contacts, 1);
    EXPECT_NEAR(sideways.wrench_T.head<3>().dot(n_side), flat.wrench_T[2], 1e-9 * flat.wrench_T[2]);
    EXPECT_NEAR(sideways.normal.dot(n_side), 1.0, 1e-12);
    // Beyond the box's edge, where the half-space would still press: nothing.
    const Eigen::Vector3d beyond =
        scene.surfaces[0].center + scene.surfaces[0].rotation * Eigen::Vector3d(0.3, 0, 0.1);
    EXPECT_EQ(plant.contact(at(plant, beyond + Eigen::Vector3d(0, 0, 0.01), {0, 0, 0})).contacts,
              0);
}

// A flat tool (a ring of spheres, Scene.h's ToolContact): pressed flat on the table each sphere
// presses by Hertz's law and their moments about the tip cancel; over a box's edge only the sphere
// above the box touches, and its force has the moment (p_C − p_T) × f about the tip. A sphere
// offset along the tool's z presses at its own centre.
TEST(PlantContact, ARingOfSpheresPressesEachAndHasTheirMoment) {
    const double depth = 1e-4;
    Scene scene = tableScene(1e8);
    scene.tool.radius = 0.005;
    scene.tool.ring = 0.03;
    scene.tool.count = 3;
    const contact::PairLaw law = contact::pairLaw(scene.surfaces[0].material, toolMaterial(scene));
    const double f1 = contact::hertzForce(law, scene.tool.radius, depth);
    {
        const Plant plant(loadModelFile(gantryPath()), scene);
        const ContactReading r =
            plant.contact(at(plant, {0.1, 0.2, scene.tool.radius - depth}, {0, 0, 0}));
        ASSERT_EQ(r.contacts, 3);
        EXPECT_NEAR(r.wrench_T[2], 3 * f1, 1e-9 * f1);
        EXPECT_NEAR(r.wrench_T.tail<3>().norm(), 0.0, 1e-9 * f1);
    }
    // A box whose top (z = 0) spans x in [0.11, 0.19]: under the sphere at +x (x = 0.13) only.
    scene.surfaces[0].kind = SurfaceKind::Box;
    scene.surfaces[0].center = {0.15, 0.2, -0.05};
    scene.surfaces[0].half = {0.04, 0.1, 0.05};
    {
        const Plant plant(loadModelFile(gantryPath()), scene);
        const ContactReading r =
            plant.contact(at(plant, {0.1, 0.2, scene.tool.radius - depth}, {0, 0, 0}));
        ASSERT_EQ(r.contacts, 1);
        EXPECT_NEAR(r.wrench_T[2], f1, 1e-9 * f1);
        EXPECT_NEAR(r.point.x(), 0.13, 1e-12);
        const Eigen::Vector3d arm(0.03, 0.0, -(scene.tool.radius - depth));  // p_C − p_T
        const Eigen::Vector3d m = arm.cross(r.wrench_T.head<3>());
        EXPECT_NEAR((r.wrench_T.tail<3>() - m).norm(), 0.0, 1e-9 * f1);
        EXPECT_NEAR(r.wrench_T[4], -0.03 * f1, 1e-6 * f1);
    }
    Scene offset = tableScene(1e8);
    offset.tool.offset = -0.05;  // the sphere 5 cm below the tip (the gantry's tool z is up)
    const Plant plant(loadModelFile(gantryPath()), offset);
    const ContactReading r =
        plant.contact(at(plant, {0.1, 0.2, 0.05 + offset.tool.radius - depth}, {0, 0, 0}));
    ASSERT_EQ(r.contacts, 1);
    EXPECT_NEAR(r.depth, depth, 1e-15);
    const double f = contact::hertzForce(
        contact::pairLaw(offset.surfaces[0].material, toolMaterial(offset)), 0.02, depth);
    EXPECT_NEAR(r.wrench_T[2], f, 1e-9 * f);
}

TEST(PlantContact, WithoutASceneThePlantHasNoContactSubsystem) {
    const Plant free(loadModelFile(gantryPath()));
    const Plant touching(loadModelFile(gantryPath()), tableScene(1e8));
    EXPECT_EQ(free.scene(), nullptr);
    EXPECT_EQ(free.system().getNumSubsystems() + 2, touching.system().getNumSubsystems());
    const SimTK::State s = free.makeState();
    EXPECT_EQ(free.contact(s).contacts, 0);
    EXPECT_EQ(free.contactDissipation(s), 0.0);
    // The states differ by the dissipated energy's one variable only.
    EXPECT_EQ(free.makeState().getNY() + 1, touching.makeState().getNY());
}

}  // namespace
}  // namespace osclab::testing
