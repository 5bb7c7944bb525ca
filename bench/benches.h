#pragma once
/// \file
/// Every bench file's Register function; RegisterAll calls them in order.

#include "bench/bench.h"

namespace bagflow::bench {

void RegisterPlantBenches(BenchList& benches);
void RegisterLpMpcBenches(BenchList& benches);
void RegisterSynthFeedbackBenches(BenchList& benches);
void RegisterTbMpcBenches(BenchList& benches);
void RegisterSumoBenches(BenchList& benches);

inline void RegisterAll(BenchList& benches) {
  RegisterPlantBenches(benches);
  RegisterLpMpcBenches(benches);
  RegisterSynthFeedbackBenches(benches);
  RegisterTbMpcBenches(benches);
  RegisterSumoBenches(benches);
}

}  // namespace bagflow::bench
