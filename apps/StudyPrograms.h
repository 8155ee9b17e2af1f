#pragma once
// The five study programs' one main (apps/StudyPrograms.cpp).
#include <string>

namespace osclab::cli {

/// Runs the study program `name` (study_lab4, study_integrators, study_singularity,
/// study_redundancy, study_robustness) with its command line; returns its exit code.
int studyMain(const std::string& name, int argc, char** argv);

}  // namespace osclab::cli
