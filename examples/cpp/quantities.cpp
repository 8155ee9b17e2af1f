// Khatib's quantities from a model file, with no session and no Simbody in the program: the
// arm's structure from its model (ChainStructure), and J, M, b, G, Lambda, mu, p at (q, dq) from
// computeOperationalSpace (<osclab/model/OpSpaceData.h>). Prints them as JSON, under the names
// `osclab inspect --json` uses (the package test compares the two).
//
//   quantities MODEL Q1..Qn [--dq DQ1..DQn]     (rad, rad/s)
#include <osclab/model/OpSpaceData.h>
#include <osclab/osclab.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>

namespace {

void print(const char* name, const Eigen::MatrixXd& m, bool last = false) {
    std::printf("  \"%s\": [", name);
    for (Eigen::Index r = 0; r < m.rows(); ++r) {
        std::printf("%s", m.cols() > 1 ? (r ? ", [" : "[") : (r ? ", " : ""));
        for (Eigen::Index c = 0; c < m.cols(); ++c) std::printf("%s%.17g", c ? ", " : "", m(r, c));
        if (m.cols() > 1) std::printf("]");
    }
    std::printf("]%s\n", last ? "" : ",");
}

}  // namespace

int main(int argc, char** argv) {
    try {
        if (argc < 3) {
            std::fprintf(stderr, "usage: quantities MODEL Q1..Qn [--dq DQ1..DQn]\n");
            return 2;
        }
        const osclab::ChainStructure arm(osclab::loadModelFile(argv[1]));
        const int n = arm.dof();
        Eigen::VectorXd q = Eigen::VectorXd::Zero(n), dq = Eigen::VectorXd::Zero(n);
        int i = 2, k = 0;
        for (; i < argc && std::strcmp(argv[i], "--dq") != 0 && k < n; ++i)
            q[k++] = std::atof(argv[i]);
        if (i < argc && std::strcmp(argv[i], "--dq") == 0)
            for (int j = 0; ++i < argc && j < n;) dq[j++] = std::atof(argv[i]);
        osclab::OpSpaceData d(arm);
        osclab::computeOperationalSpace(arm, q, dq, d);
        std::printf("{\n");
        print("position", d.p_WT);
        print("J", d.J);
        print("Jdot_qdot", d.Jdot_qdot);
        print("M", d.M);
        print("b", d.b);
        print("G", d.G);
        print("Lambda", d.Lambda);
        print("mu", d.mu);
        print("p", d.p, true);
        std::printf("}\n");
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "quantities: %s\n", e.what());
        return 2;
    }
}
