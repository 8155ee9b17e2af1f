// Checks that osclab, Orocos KDL and MuJoCo compute the same operational-space set on seeded
// random states of a model (relative agreement 1e-8), and prints the worst difference per peer.
// Exit 0 when they agree, 1 when not, 2 for a bad model file.
#include <cstdlib>
#include <iostream>
#include <random>

#include "model/ModelFile.h"
#include "peers/KdlArm.h"
#include "peers/MujocoArm.h"
#include "peers/OsclabArm.h"

int main(int argc, char** argv) {
    using namespace osclab;
    using namespace osclab::peers;
    try {
        const RobotModel model = loadModelFile(argc > 1 ? argv[1] : defaultModelPath());
        OsclabArm os(model);
        KdlArm kdl(model);
        MujocoArm mj(model);
        std::mt19937 rng(7);
        std::uniform_real_distribution<double> u(-1.0, 1.0);
        OpSpaceSet a(model.dof()), b(model.dof()), c(model.dof());
        double worst_kdl = 0, worst_mj = 0;
        std::string what_kdl, what_mj;
        for (int k = 0; k < 100; ++k) {
            Eigen::VectorXd q(model.dof()), dq(model.dof());
            for (int i = 0; i < model.dof(); ++i) q[i] = 1.5 * u(rng), dq[i] = u(rng);
            q[4] = 0.6 + 0.5 * u(rng);
            os.compute(q, dq, a);
            kdl.compute(q, dq, b);
            mj.compute(q, dq, c);
            if (k == 0 && std::getenv("OSCLAB_PEERS_VERBOSE")) {
                std::cout << "osclab b " << a.b.transpose() << "\nkdl    b " << b.b.transpose()
                          << "\nmujoco b " << c.b.transpose() << "\nosclab G " << a.G.transpose()
                          << "\nkdl    G " << b.G.transpose() << "\nmujoco G " << c.G.transpose()
                          << "\nosclab Jdq " << a.Jdot_qdot.transpose() << "\nkdl    Jdq "
                          << b.Jdot_qdot.transpose() << "\nmujoco Jdq " << c.Jdot_qdot.transpose()
                          << "\nM diff kdl " << (a.M - b.M).cwiseAbs().maxCoeff() << " mujoco "
                          << (a.M - c.M).cwiseAbs().maxCoeff() << "\nJ diff kdl "
                          << (a.J - b.J).cwiseAbs().maxCoeff() << " mujoco "
                          << (a.J - c.J).cwiseAbs().maxCoeff() << "\n";
            }
            std::string w;
            double d = relativeDifference(a, b, &w);
            if (d > worst_kdl) worst_kdl = d, what_kdl = w;
            d = relativeDifference(a, c, &w);
            if (d > worst_mj) worst_mj = d, what_mj = w;
        }
        std::cout << "KDL:    worst relative difference " << worst_kdl << " (" << what_kdl << ")\n"
                  << "MuJoCo: worst relative difference " << worst_mj << " (" << what_mj << ")\n";
        return worst_kdl <= 1e-8 && worst_mj <= 1e-8 ? 0 : 1;
    } catch (const ModelError& e) {
        std::cerr << "check_peers: " << e.what() << "\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "check_peers: " << e.what() << "\n";
        return 1;
    }
}
