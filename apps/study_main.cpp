// The main of every study program: OSCLAB_STUDY names it (apps/CMakeLists.txt builds this file
// once per program); the programs themselves are one table in StudyPrograms.cpp.
#include "StudyPrograms.h"

#ifndef OSCLAB_STUDY
#error "OSCLAB_STUDY must name the study program"
#endif

int main(int argc, char** argv) { return osclab::cli::studyMain(OSCLAB_STUDY, argc, argv); }
