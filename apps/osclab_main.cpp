// The osclab program: its command line is apps/OsclabMain.cpp.
#include "OsclabMain.h"

int main(int argc, char** argv) { return osclab::cli::osclabMain(argc, argv); }
