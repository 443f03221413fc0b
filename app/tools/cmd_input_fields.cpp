// `dss input-fields`: the field table of the host's input files (host/input_fields.hpp) as
// Markdown, the table of docs/host-inputs.md.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>

#include "host/input_fields.hpp"
#include "tools/output_file.hpp"
#include "tools/subcommands.hpp"

namespace dss::tools {

namespace {

std::string kind_text(const host::InputField& f) {
  switch (f.kind) {
    case host::FieldKind::kObject: return "object";
    case host::FieldKind::kNumber: return "number";
    case host::FieldKind::kInteger: return "integer";
    case host::FieldKind::kNumberArray: return std::to_string(f.size) + " numbers";
    case host::FieldKind::kMatrix3: return "3x3 numbers";
    case host::FieldKind::kString: return "string";
    case host::FieldKind::kArray: return "array";
    case host::FieldKind::kSquareMatrix: return std::to_string(f.size) + "x" + std::to_string(f.size) + " numbers";
    case host::FieldKind::kNameList: return std::to_string(f.size) + " names";
  }
  return "?";
}

std::string range_text(const host::InputField& f) {
  if (f.kind == host::FieldKind::kString || f.kind == host::FieldKind::kNameList) {
    std::string list = f.choices;  // '|' would split a Markdown table cell
    for (std::size_t i = list.find('|'); i != std::string::npos; i = list.find('|', i))
      list.replace(i, 1, ", ");
    return list;
  }
  if (f.kind == host::FieldKind::kObject || f.kind == host::FieldKind::kArray) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "[%.10g, %.10g]", f.lo, f.hi);
  return buf;
}

void print_table(const char* title, host::InputFile file) {
  std::printf("### %s\n\n| field | type | unit | range | range from | meaning |\n"
              "| --- | --- | --- | --- | --- | --- |\n", title);
  for (const host::InputField& f : host::input_fields(file))
    std::printf("| `%s` | %s | %s | %s | %s | %s |\n", f.path.c_str(), kind_text(f).c_str(),
                f.unit.c_str(), range_text(f).c_str(), f.source.c_str(), f.meaning.c_str());
  std::printf("\n");
}

}  // namespace

int run_input_fields(int argc, char** argv) {
  CLI::App app{"Print the field table of the configuration and the observation log (type, unit, "
               "range) as Markdown: what every host tool checks its inputs against."};
  app.name("dss input-fields");
  CLI11_PARSE(app, argc, argv);
  print_table("Configuration", host::InputFile::kConfig);
  print_table("Observation log (one frame per line)", host::InputFile::kLog);
  return finish_stdout("dss input-fields", kExitOk);
}

}  // namespace dss::tools
