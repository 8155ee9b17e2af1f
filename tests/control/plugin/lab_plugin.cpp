// The test plugin (control/ControllerPlugin.h): the lab's track and ntrack on the public
// interface (tests/control/LabTrack.h) as plugtrack and plugntrack, or, built with
// OSCLAB_TEST_REPLACE, under the built-ins' own names track and ntrack (loaded with --replace).
#include "control/ControllerPlugin.h"
#include "control/LabTrack.h"

OSCLAB_CONTROLLER_PLUGIN(out) {
#ifdef OSCLAB_TEST_REPLACE
    out.push_back(osclab::testing::labTrack("track", true));
    out.push_back(osclab::testing::labTrack("ntrack", false));
#else
    out.push_back(osclab::testing::labTrack("plugtrack", true));
    out.push_back(osclab::testing::labTrack("plugntrack", false));
#endif
}
