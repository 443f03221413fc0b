#pragma once
// The `dss` host tool is one binary with subcommands; each lives in its own cmd_*.cpp and is
// listed once in dss_main.cpp. A subcommand gets argv with its own name as argv[0].
namespace dss::tools {

int run_demo(int argc, char** argv);
int run_montecarlo(int argc, char** argv);
int run_simulate(int argc, char** argv);
int run_decode(int argc, char** argv);
int run_deflection(int argc, char** argv);
int run_solve(int argc, char** argv);
int run_calibrate(int argc, char** argv);
int run_upload_calibration(int argc, char** argv);
int run_probe(int argc, char** argv);
int run_record_frame(int argc, char** argv);
int run_hil(int argc, char** argv);
int run_input_fields(int argc, char** argv);

}  // namespace dss::tools
