#pragma once
// Every field of the host's input files (configuration and observation log, docs/file-formats.md)
// with its type, unit and physical range, and the one reader that applies them. Fields that the
// firmware also holds (protocol/settings.hpp) take their ranges from the firmware's field list,
// so a range is written once. `dss fields` prints this table (docs/host-inputs.md).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "host/validated_json.hpp"

namespace dss::host {

enum class FieldKind : std::uint8_t {
  kObject,       // a JSON object of the fields under it
  kNumber,       // a finite number in [lo, hi]
  kInteger,      // an integer in [lo, hi]
  kNumberArray,  // `size` finite numbers, each in [lo, hi]
  kMatrix3,      // 3 rows of 3 finite numbers, each in [lo, hi]
  kString,       // one of `choices` ("" = any string, checked by its parser)
  kArray,        // an array of the objects described by "<path>[]" fields
  kSquareMatrix, // `size` rows of `size` finite numbers, each in [lo, hi]
  kNameList,     // `size` strings, exactly the names of `choices` in that order
};

struct InputField {
  std::string path;     // "calibration.T_cal_c", "stars[].ra"
  FieldKind kind = FieldKind::kNumber;
  int size = 0;         // kNumberArray, kSquareMatrix, kNameList
  std::string unit;     // "deg C", "arcsec", "" for none
  double lo = 0.0, hi = 0.0;
  std::string choices;  // kString: "earth", "refco|bennett"
  std::string source;   // where the range comes from ("firmware: protocol/settings.hpp", ...)
  std::string meaning;
};

enum class InputFile : std::uint8_t { kConfig, kLog };
const std::vector<InputField>& input_fields(InputFile file);
// The field at `path` (array indices written as "[]"), or nullptr.
const InputField* find_input_field(InputFile file, std::string_view path);

// Reads fields of one document by their table entry. Every error names the field by its path
// ("stars[2].dec") and, where known, the line of its key; the first error is kept.
class FieldReader {
 public:
  FieldReader(InputFile file, const KeyLines* key_lines = nullptr)
      : file_(file), lines_(key_lines) {}

  // Fields under "calibration." are read without their range (the firmware's own refusal is
  // tested through dss upload-calibration --no-local-check); finite still.
  void skip_calibration_ranges() { skip_calibration_ranges_ = true; }

  // Every key of `obj` (the object at `path`, "" = top level) must be in the table: an unknown
  // key is an error with the nearest known name; at the top level only a warning.
  bool known_keys(const nlohmann::json& obj, const std::string& path);

  // `key` of `obj`, the object at `path` ("" or "stars[3]"). Absent or null: out untouched.
  bool number(const nlohmann::json& obj, const std::string& path, const char* key,
              std::optional<double>& out);
  bool number_into(const nlohmann::json& obj, const std::string& path, const char* key, double& out);
  bool integer(const nlohmann::json& obj, const std::string& path, const char* key,
               std::optional<std::int64_t>& out);
  bool numbers(const nlohmann::json& obj, const std::string& path, const char* key, double* out,
               bool& present);
  bool matrix3(const nlohmann::json& obj, const std::string& path, const char* key,
               double (&out)[3][3], bool& present);
  // A square matrix (rows) of f.size x f.size numbers into `out` (row-major, size^2 values).
  bool square_matrix(const nlohmann::json& obj, const std::string& path, const char* key,
                     std::vector<double>& out, bool& present);
  // A list of names that must equal the field's `choices` in order.
  bool name_list(const nlohmann::json& obj, const std::string& path, const char* key, bool& present);
  bool string(const nlohmann::json& obj, const std::string& path, const char* key,
              std::optional<std::string>& out);
  bool object(const nlohmann::json& obj, const std::string& path, const char* key,
              const nlohmann::json*& out);
  bool array(const nlohmann::json& obj, const std::string& path, const char* key,
             const nlohmann::json*& out);

  // Records an error about the field at `full_path` (a check beyond the table, e.g. a norm).
  bool fail(const std::string& full_path, const std::string& what);

  const std::string& error() const { return error_; }
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  const InputField* spec(const std::string& full_path, FieldKind kind);
  bool in_range(const InputField& f, const std::string& full_path, double v);
  bool element(const InputField& f, const std::string& full_path, const nlohmann::json& e,
               double& out);
  // An n x n array of rows at `full_path` into `out` (row-major, n^2 values).
  bool square_rows(const InputField& f, const std::string& full_path, const nlohmann::json& value,
                   std::size_t n, double* out);

  InputFile file_;
  const KeyLines* lines_;
  bool skip_calibration_ranges_ = false;
  std::string error_;
  std::vector<std::string> warnings_;
};

// The known key nearest to `key` among the fields directly under `parent`, or "".
std::string nearest_key(InputFile file, const std::string& parent, const std::string& key);

// "earth|mars" style lists are split on '|'.
bool is_choice(const std::string& choices, const std::string& value);

}  // namespace dss::host
