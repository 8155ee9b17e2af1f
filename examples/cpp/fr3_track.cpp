// The Franka FR3 from its URDF: hold, then track a pose with the posture task in the null space,
// recording a gather file at 200 Hz; prints the final error. The same motion as the shell script
// fr3_track.osc beside this file (the package test compares the two gather files byte for byte).
//
//   fr3_track [OUT.csv]        (default fr3_track.csv)
#include <osclab/osclab.h>

#include <cmath>
#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
    const std::string out = argc > 1 ? argv[1] : "fr3_track.csv";
    try {
        using namespace osclab;
        std::printf("data: %s\n", dataDirectory().c_str());
        Session arm(loadModelFile(dataDirectory() + "/models/fr3.urdf"));

        arm.setGains(400, 40);                      // kp 1/s^2, kv 1/s (joint and operational)
        arm.setGains(25, 10, GainFamily::Posture);  // the null-space posture task
        const double deg = M_PI / 180.0;
        Eigen::VectorXd q0(7);
        q0 << 3.3, -30.9, 13.8, -115.6, 7.0, 85.5, 60.7;
        q0 *= deg;
        arm.setQ(q0);
        arm.setPosture(q0);  // the posture task pulls the elbow back to where it starts

        Recorder gather(arm, out, 200, /*overwrite=*/true);
        arm.attach(gather);
        arm.hold();
        arm.run(0.5);
        const Pose goal = Pose::with(
            {0.6, -0.05, 0.25},
            Orientation::quaternion(0.054119610, -0.378837271, 0.914594075, -0.130656297));
        const TrackPlan plan = arm.track(goal);
        std::printf("track: %.3f s, set by %s\n", plan.duration, plan.binding.c_str());
        arm.run(3.0);
        arm.detach(gather);

        std::printf("final position error %.3g m after %.2f s; %ld rows in %s\n",
                    arm.goalDistance(), arm.time(), gather.rowCount(), out.c_str());
        return 0;
    } catch (const osclab::SessionError& e) {
        std::fprintf(stderr, "fr3_track: %s\n", e.what());
        return 2;
    } catch (const osclab::SimulationError& e) {  // a divergence (DivergenceError) among them
        std::fprintf(stderr, "fr3_track: %s\n", e.what());
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "fr3_track: %s\n", e.what());
        return 1;
    }
}
