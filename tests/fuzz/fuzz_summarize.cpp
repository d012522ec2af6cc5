// Fuzzes `wolf summarize` on damaged result files: the input decides which of
// the objects summarize reads exist in a generated HDF5 file, their shapes
// (0..40 rows, 0..6 columns) and values (NaN and infinities included), plus
// the lines of a campaign manifest that lists it. The files are valid HDF5
// (HDF5's own parser is not under test); their contents are untrusted.
//
// Allowed outcomes: summaries, or InputError for a malformed manifest.
#include <fuzzer/FuzzedDataProvider.h>
#include <unistd.h>

#include <Eigen/Core>
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "wolf/core/error.hpp"
#include "wolf/io/hdf5_file.hpp"
#include "wolf/runner/summarize.hpp"

namespace {

Eigen::MatrixXd fuzzed_matrix(FuzzedDataProvider& in) {
  const int rows = in.ConsumeIntegralInRange(0, 40), cols = in.ConsumeIntegralInRange(0, 6);
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index k = 0; k < m.size(); ++k) m.data()[k] = in.ConsumeFloatingPoint<double>();
  return m;
}

void write_fuzzed_file(FuzzedDataProvider& in, const std::string& path) {
  wolf::Hdf5Writer h5(path);
  if (in.ConsumeBool())
    h5.set_attribute("/", "complete", in.ConsumeIntegralInRange<std::int64_t>(-1, 2));
  if (in.ConsumeBool()) h5.set_attribute("/", "mode", in.ConsumeRandomLengthString(12));
  if (in.ConsumeBool()) h5.create_group("/run");
  if (in.ConsumeBool()) h5.create_group("/agents");
  bool sun_blocking_group = false;
  for (const std::string dataset :
       {"/metrics/constraints", "/metrics/tube/worst_utilisation", "/solver/steps",
        "/metrics/jamming/sinr_dB", "/metrics/jamming/p_det",
        "/metrics/sun_blocking/state_of_charge", "/metrics/sun_blocking/panel_gain"}) {
    if (!in.ConsumeBool()) continue;
    h5.write_matrix(dataset, fuzzed_matrix(in));
    sun_blocking_group |= dataset.rfind("/metrics/sun_blocking/", 0) == 0;
  }
  if (in.ConsumeBool()) {
    h5.create_group("/solver/summary");
    if (in.ConsumeBool())
      h5.set_attribute("/solver/summary", "iterations", in.ConsumeIntegral<std::int64_t>());
    if (in.ConsumeBool())
      h5.set_attribute("/solver/summary", "total_time_s", in.ConsumeFloatingPoint<double>());
  }
  if (in.ConsumeBool()) {
    if (!sun_blocking_group) h5.create_group("/metrics/sun_blocking");
    if (in.ConsumeBool())
      h5.set_attribute("/metrics/sun_blocking", "safe_mode_time_s",
                       in.ConsumeFloatingPoint<double>());
  }
  h5.close();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  const std::string stem = "/tmp/wolf_fuzz_summarize_" + std::to_string(::getpid());
  const std::string h5_path = stem + ".h5", csv_path = stem + ".csv";
  try {
    write_fuzzed_file(in, h5_path);
  } catch (const wolf::RunError&) {
    return 0;  // a combination the writer refuses (e.g. a group over a dataset)
  }
  {
    std::ofstream csv(csv_path);
    csv << "index,seed,mode,status,path\n";
    const int lines = in.ConsumeIntegralInRange(0, 4);
    for (int k = 0; k < lines; ++k) {
      if (in.ConsumeBool()) {
        csv << k << ",1,wolf," << (in.ConsumeBool() ? "ok" : "failed") << "," << h5_path << "\n";
      } else {
        csv << in.ConsumeRandomLengthString(40) << "\n";
      }
    }
  }
  for (const std::vector<std::string>& inputs :
       {std::vector<std::string>{h5_path}, std::vector<std::string>{csv_path, h5_path}}) {
    try {
      const auto summaries = wolf::summarize_runs(inputs);
      (void)wolf::format_summary_text(summaries);
      (void)wolf::format_summary_json(summaries);
    } catch (const wolf::InputError&) {
    }
  }
  ::unlink(h5_path.c_str());
  ::unlink(csv_path.c_str());
  return 0;
}
