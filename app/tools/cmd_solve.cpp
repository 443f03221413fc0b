// `dss solve`: observation log + configuration -> one fix per line (docs/file-formats.md) on stdout.
// Single frames by default; --batch N pools N consecutive frames; --per-orientation pools every
// frame of one `orientation`. Malformed lines give a message on stderr with the line number and
// a "valid": false fix; the run goes on. A summary goes to stderr.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>

#include "host/catalog_lookup.hpp"
#include "host/config.hpp"
#include "host/fix_record.hpp"
#include "host/leap_seconds_file.hpp"
#include "host/observation_log.hpp"
#include "host/solve_pipeline.hpp"
#include "tools/deflection_source.hpp"
#include "tools/output_file.hpp"
#include "tools/shared_options.hpp"
#include "tools/subcommands.hpp"

namespace dss::tools {

namespace {

struct Counts {
  int fixes_valid = 0, fixes_invalid = 0, stars_unidentified = 0;
};

void emit(const host::FixRecord& fix, Counts& counts) {
  if (std::ferror(stdout)) return;  // a failed write is reported once, at the end
  std::printf("%s\n", host::to_json_line(fix).c_str());
  if (fix.valid) {
    ++counts.fixes_valid;
  } else {
    ++counts.fixes_invalid;
  }
}

void emit_malformed(const host::LogLineResult& r, Counts& counts) {
  std::fprintf(stderr, "dss solve: %s\n", r.error.c_str());
  host::FixRecord bad;
  bad.t = r.t;
  bad.error = r.error;
  emit(bad, counts);
}

void solve_group(const std::vector<const host::ObservationFrame*>& group, host::SolveSession& session,
                 host::CatalogLookup& catalog, Counts& counts) {
  if (group.empty()) return;
  // Candidates for identification move by their proper motion to the group's epoch.
  catalog.begin_solve(static_cast<double>(group.front()->utc.t_utc_us - 946728000000000LL) /
                      (86400e6 * 365.25));
  host::PipelineCounters pc;
  host::FixRecord fix = session.solve(group, &pc);
  counts.stars_unidentified += pc.stars_unidentified;
  if (!fix.valid) {
    if (fix.error.rfind("line ", 0) == 0) {
      std::fprintf(stderr, "dss solve: %s\n", fix.error.c_str());
    } else {
      std::fprintf(stderr, "dss solve: line %d: %s\n", group.front()->line, fix.error.c_str());
    }
  }
  emit(fix, counts);
}

}  // namespace

int run_solve(int argc, char** argv) {
  CLI::App app{
      "Solve an observation log (JSON Lines, docs/file-formats.md) for position; one fix line per solve "
      "on stdout, messages and a summary on stderr."};
  app.name("dss solve");
  std::string config_path, log_path, nutation = "2000b", leap_seconds_path, body;
  int batch = 1;
  bool per_orientation = false, unit_norm = false, no_diurnal = false, strict = false;
  double fast_path_max_s = 60.0, height_m = defaults::kSiteHeightM, identify_tolerance_arcsec = 120.0;
  app.add_option("--config", config_path,
                 "configuration JSON (docs/file-formats.md); every field optional, omitted = defaults");
  app.add_option("--log", log_path, "observation log, JSON Lines ('-' = stdin)")->required();
  auto* batch_opt = app.add_option("--batch", batch, "pool N consecutive frames into one solve")
                        ->check(CLI::Range(1, 1000000));
  app.add_flag("--per-orientation", per_orientation,
               "pool all frames of one \"orientation\" into one solve (frames without one are "
               "solved alone)")
      ->excludes(batch_opt);
  app.add_option("--nutation", nutation, "nutation model: 2000b (default, as the firmware) or 2000a")
      ->check(CLI::IsMember({"2000b", "2000a"}));
  app.add_flag("--unit-norm", unit_norm, "use the exact unit-norm (Lagrange) solve, eq. 17-22");
  app.add_flag("--no-diurnal-iteration", no_diurnal,
               "leave the diurnal aberration out (default: at the solved position, moved when a "
               "fix lands more than 6 km from it)");
  app.add_option("--fast-path-max-s", fast_path_max_s,
                 "frames within this many seconds of the last full reduction of the astronomy use "
                 "the fast Earth rotation (about the CIP), as the firmware; others get the full "
                 "reduction")
      ->check(CLI::Range(0.0, 86400.0));
  add_height_option(app, height_m);  // the observer's, for the diurnal aberration
  add_body_option(app, body);
  app.add_option("--identify-tolerance-arcsec", identify_tolerance_arcsec,
                 "stars with neither ra/dec nor a catalog id are identified from q_si: nearest "
                 "catalog star (V <= 9) within this angle, magnitude-checked, ambiguous rejected")
      ->check(CLI::Range(0.1, 3600.0));
  app.add_option("--leap-seconds", leap_seconds_path,
                 "leap-second table in the IERS leap-seconds.list format (e.g. tzdata's "
                 "/usr/share/zoneinfo/leap-seconds.list); default: the built-in table");
  app.add_flag("--strict", strict, "stop at the first malformed line (exit status 1)");
  app.footer(
      "Exit status: 0 when every line gave a valid fix; 1 when any line was malformed or "
      "gave no valid fix (all lines malformed included), an input could not be read or stdout "
      "not written; 2 for a wrong command line (docs/host-inputs.md).");
  app.get_formatter()->column_width(30);
  CLI11_PARSE(app, argc, argv);

  host::Config config;
  if (!config_path.empty()) {
    const host::ConfigParseResult r = host::load_config_file(config_path, config);
    if (!r.ok) {
      std::fprintf(stderr, "dss solve: %s\n", r.error.c_str());
      return kExitRejected;
    }
  }
  astro::LeapSecondTable leap_table = astro::LeapSecondTable::builtin();
  if (!leap_seconds_path.empty()) {
    std::string error;
    if (!host::load_leap_seconds_file(leap_seconds_path, leap_table, error)) {
      std::fprintf(stderr, "dss solve: %s\n", error.c_str());
      return kExitRejected;
    }
  }
  std::ifstream file;
  std::istream* in = &std::cin;
  if (log_path != "-") {
    std::string error;
    if (!open_input_file(log_path, file, error)) {
      std::fprintf(stderr, "dss solve: log: %s\n", error.c_str());
      return kExitRejected;
    }
    in = &file;
  }
  host::PipelineOptions options;
  options.nutation = nutation == "2000a" ? &astro::nutation_iau2000a : &astro::nutation_iau2000b;
  options.unit_norm = unit_norm;
  options.diurnal_iteration = !no_diurnal;
  options.fast_path_max_s = fast_path_max_s;
  options.h_m = height_m;
  options.leap_seconds = &leap_table;
  if (config.deflection_from_model) {
    std::string error;
    const auto model = load_configured_deflection(config, error);
    if (!model) {
      std::fprintf(stderr, "dss solve: %s\n", error.c_str());
      return kExitRejected;
    }
    options.deflection_model = deflection_at_site(model);
  }
  host::CatalogLookup catalog(identify_tolerance_arcsec * kRadPerArcsec);
  options.lookup = catalog.function();

  host::SolveSession session(config, options);
  host::ObservationLogReader reader(*in, leap_table);
  Counts counts;
  host::LogLineResult line;
  std::vector<std::unique_ptr<host::ObservationFrame>> keep;  // frames referenced by groups
  std::vector<const host::ObservationFrame*> group;
  std::map<std::int32_t, std::vector<const host::ObservationFrame*>> by_orientation;
  std::vector<std::int32_t> orientation_order;
  int frames_read = 0, frames_without_temp = 0, warnings = 0;
  constexpr int kMaxWarnings = 5;
  while (reader.next(line)) {
    if (!line.frame) {
      emit_malformed(line, counts);
      if (strict) {
        std::fprintf(stderr, "dss solve: --strict: stopped at line %d\n", reader.lines_read());
        return finish_stdout("dss solve", kExitRejected);
      }
      continue;
    }
    ++frames_read;
    for (const std::string& w : line.warnings)
      if (++warnings <= kMaxWarnings) std::fprintf(stderr, "dss solve: %s\n", w.c_str());
    if (line.frame->incl && !line.frame->incl->temp_c && ++frames_without_temp <= 5)
      std::fprintf(stderr, "dss solve: line %d: no incl.temp_c: taken at T_cal_c = %g deg C\n",
                   line.frame->line, config.incl.t_cal_c);
    keep.push_back(std::make_unique<host::ObservationFrame>(std::move(*line.frame)));
    const host::ObservationFrame* f = keep.back().get();
    if (per_orientation) {
      if (!f->orientation) {
        solve_group({f}, session, catalog, counts);
        keep.pop_back();
        continue;
      }
      auto& g = by_orientation[*f->orientation];
      if (g.empty()) orientation_order.push_back(*f->orientation);
      g.push_back(f);
      continue;
    }
    group.push_back(f);
    if (static_cast<int>(group.size()) == batch) {
      solve_group(group, session, catalog, counts);
      group.clear();
      keep.clear();
    }
  }
  solve_group(group, session, catalog, counts);  // a final, shorter batch
  for (std::int32_t o : orientation_order) solve_group(by_orientation[o], session, catalog, counts);

  std::fprintf(stderr,
               "dss solve: %d lines, %d frames, %d malformed; %d fixes valid, %d invalid; "
               "%d stars unidentified\n",
               reader.lines_read(), frames_read, reader.malformed(), counts.fixes_valid,
               counts.fixes_invalid, counts.stars_unidentified);
  if (frames_without_temp > 0)
    std::fprintf(stderr,
                 "dss solve: %d frames without incl.temp_c: taken at T_cal_c = %g deg C (no "
                 "temperature correction)\n",
                 frames_without_temp, config.incl.t_cal_c);
  const fix::PipelineCounters& fc = session.pipeline().counters();
  if (fc.leap_crossings > 0)
    std::fprintf(stderr,
                 "dss solve: the log crosses a leap second: %u frames after it use dut1_s + the "
                 "step (UT1 - UTC at the first frame, UT1 kept continuous)\n",
                 static_cast<unsigned>(fc.leap_crossings));
  std::fprintf(stderr, "dss solve: integrity: %u stars excluded, %u frames refused (",
               static_cast<unsigned>(fc.stars_excluded), static_cast<unsigned>(fc.frames_refused));
  bool first_reason = true;
  for (int i = 0; i < fix::kIntegrityCount; ++i) {
    const auto st = static_cast<fix::Integrity>(i);
    if (fix::integrity_allows_fix(st) || fc.by_integrity[static_cast<std::size_t>(i)] == 0) continue;
    std::fprintf(stderr, "%s%u %s", first_reason ? "" : ", ",
                 static_cast<unsigned>(fc.by_integrity[static_cast<std::size_t>(i)]), fix::to_string(st));
    first_reason = false;
  }
  std::fprintf(stderr, ")\n");
  const host::CatalogLookupCounts& cc = catalog.counts();
  using catalog::IdentifyStatus;
  auto by = [&](IdentifyStatus st) { return cc.by_attitude[static_cast<std::size_t>(st)]; };
  std::fprintf(stderr,
               "dss solve: catalog: %d by id, %d unknown ids; by attitude: %d matched, %d "
               "ambiguous, %d no match, %d magnitude mismatch; %d without q_si\n",
               cc.by_id, cc.id_unknown, by(IdentifyStatus::kMatched),
               by(IdentifyStatus::kAmbiguous), by(IdentifyStatus::kNoMatch),
               by(IdentifyStatus::kMagnitudeMismatch), cc.no_attitude);
  if (frames_read == 0 && reader.malformed() == 0)
    std::fprintf(stderr, "dss solve: the log has no frames\n");
  const bool all_good = counts.fixes_invalid == 0 && counts.fixes_valid > 0;
  return finish_stdout("dss solve", all_good ? kExitOk : kExitRejected);
}

}  // namespace dss::tools
