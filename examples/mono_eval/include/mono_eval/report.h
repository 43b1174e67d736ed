// The lines the monocular tools print about an evaluation, in one format that scripts parse
// (examples/mono_opencv/compare_tsukuba.sh):
//   ATE (Sim(3), N <what>): rmse X cm = Y % of the Z m path (mean .. cm, max .. cm), scale S
//   RPE (consecutive <what>, N pairs): trans rmse X cm, rot rmse Y deg
// and small helpers the command-line tools share. Hosted (std::string).
#pragma once

#include <cstdio>
#include <string>

#include "mono_eval/evaluate.h"

namespace rbslam::mono_eval {

/// Prints the ATE and RPE lines of `r` for `what` ("frames", "key frames").
void PrintAteRpe(std::FILE* out, const EvalResult& r, const char* what);

/// "ATE X cm = Y % of Z m (Sim(3), N <what>)": a plot caption.
std::string AteCaption(const EvalResult& r, const char* what);

/// A whole-string number within [lo, hi] (finite); false otherwise (*v untouched).
bool ParseDouble(const char* s, double lo, double hi, double* v);
/// A whole-string base-10 integer within [lo, hi]; false otherwise (*v untouched).
bool ParseLong(const char* s, long lo, long hi, long* v);

/// mkdir -p; false when a part exists and is not a folder or cannot be created.
bool MakeDirs(const std::string& dir);

}  // namespace rbslam::mono_eval
