#pragma once
// The one way osclab includes Simbody. Debian's Simbody 3.7 is built without NDEBUG, and its
// headers change class layouts under NDEBUG: code compiled with -DNDEBUG against it crashes in
// realizeTopology. Refuse to compile such a translation unit instead.
#ifdef NDEBUG
#error \
    "Simbody (Debian 3.7) is built without NDEBUG: compile code that includes it without -DNDEBUG"
#endif

#include <Simbody.h>
