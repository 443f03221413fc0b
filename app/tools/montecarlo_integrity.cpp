#include "tools/montecarlo_integrity.hpp"

#include <cstdio>
#include <filesystem>

#include "tools/output_file.hpp"
#include "tools/progress_bar.hpp"
#include "tools/subcommands.hpp"

namespace dss::tools {

namespace {

double ratio(long a, long b) { return b ? static_cast<double>(a) / static_cast<double>(b) : 0.0; }

std::string fmt(const char* format, auto... args) {
  char buf[512];
  std::snprintf(buf, sizeof buf, format, args...);
  return buf;
}

std::string frame_row(const hil::FaultFrame& f) {
  return fmt("%s,%.3f,%d,%d,%s,%d,%d,%.3f,%.3f,%.3f\n", hil::to_string(f.fault), f.elev_arcsec, f.n_stars,
             f.valid ? 1 : 0, fix::to_string(f.integrity), f.n_excluded, f.fault_excluded ? 1 : 0, f.err_m,
             f.sigma_geo_m, f.pl_m);
}

// One row per fault class: rates over its frames, and the single faults the test can see.
std::string rates_csv(const hil::FaultMonteCarloResult& r) {
  std::string csv =
      "fault,frames,alarm_rate,valid_rate,over_pl,over_pl_rate,over_5_sigma,detectable,"
      "detectable_excluded_rate,detectable_missed_rate\n";
  for (int i = 0; i < hil::kStarFaultCount; ++i) {
    const hil::FaultTally& t = r.tally[static_cast<std::size_t>(i)];
    if (t.frames == 0) continue;
    csv += fmt("%s,%ld,%.6f,%.6f,%ld,%.3e,%ld,%ld,%.6f,%.3e\n", hil::to_string(static_cast<hil::StarFault>(i)),
               t.frames, ratio(t.alarms, t.frames), ratio(t.valid, t.frames), t.over_pl,
               ratio(t.over_pl, t.valid), t.over_5_sigma, t.detectable, ratio(t.detectable_excluded, t.detectable),
               ratio(t.detectable_missed, t.detectable));
  }
  return csv;
}

void print_table(const hil::FaultMonteCarloOptions& o, const hil::FaultMonteCarloResult& r) {
  std::printf("integrity Monte Carlo: p_false_alarm %g, integrity_risk %g, p_fault_per_star %g, "
              "max_excluded %d, seed %llu\n",
              o.integrity.p_false_alarm, o.integrity.integrity_risk, o.integrity.p_fault_per_star,
              o.integrity.max_excluded, static_cast<unsigned long long>(o.seed));
  std::printf("%-14s %8s %9s %9s %9s %10s %22s\n", "fault", "frames", "alarm", "valid", "error>PL",
              "error>5sig", ">=60\" elev: excl/missed");
  long valid = 0, over = 0;
  for (int i = 0; i < hil::kStarFaultCount; ++i) {
    const hil::FaultTally& t = r.tally[static_cast<std::size_t>(i)];
    if (t.frames == 0) continue;
    valid += t.valid;
    over += t.over_pl;
    std::printf("%-14s %8ld %9.5f %9.5f %9.2e %10ld", hil::to_string(static_cast<hil::StarFault>(i)), t.frames,
                ratio(t.alarms, t.frames), ratio(t.valid, t.frames), ratio(t.over_pl, t.valid), t.over_5_sigma);
    if (t.detectable)
      std::printf("  %ld: %.4f / %.2e", t.detectable, ratio(t.detectable_excluded, t.detectable),
                  ratio(t.detectable_missed, t.detectable));
    std::printf("\n");
  }
  std::printf("valid fixes beyond their protection level: %ld of %ld (%.2e, configured risk %g)\n", over, valid,
              ratio(over, valid), o.integrity.integrity_risk);
  std::printf("median protection level / sigma_geo (clean frames): %.2f\n", r.median_pl_over_sigma);
}

}  // namespace

int run_integrity_figure(const hil::FaultMonteCarloOptions& o, const std::string& out_dir) {
  std::string frames = "fault,elev_arcsec,n_stars,valid,integrity,n_excluded,fault_excluded,err_m,sigma_geo_m,pl_m\n";
  ProgressBar bar("integrity");
  const hil::FaultMonteCarloResult r = hil::run_fault_montecarlo(
      o, [&](const hil::FaultFrame& f) { frames += frame_row(f); }, [&](long d, long t) { bar.update(d, t); });
  long solved = 0;
  for (const hil::FaultTally& t : r.tally) solved += t.frames;
  if (solved == 0) {
    std::fprintf(stderr, "dss montecarlo: integrity: no frame had %d stars in view; nothing written\n", o.min_stars);
    return kExitRejected;
  }
  const std::filesystem::path dir(out_dir);
  if (!write_montecarlo_table(dir / "integrity_rates.csv", rates_csv(r)) || !write_montecarlo_table(dir / "integrity_frames.csv", frames))
    return kExitRejected;
  print_table(o, r);
  return finish_stdout("dss montecarlo", kExitOk);
}

bool write_montecarlo_table(const std::filesystem::path& path, const std::string& text) {
  OutputFile f(path.string());
  if (!f.write(text) || !f.commit()) {
    std::fprintf(stderr, "dss montecarlo: %s\n", f.error().c_str());
    return false;
  }
  std::fprintf(stderr, "dss montecarlo: wrote %s\n", path.c_str());
  return true;
}

}  // namespace dss::tools
