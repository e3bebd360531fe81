// InputError: the one exception calib throws for bad user input (curve CSVs, their metadata
// JSON, material cards read back). It names where the problem is (file, line, column or card
// field) and which rule was broken, so a user can fix the file without reading code. The CLI
// catches it and exits with code 2 (usage/input error), distinct from internal failures.
//
// what() looks like
//   experiments/x.csv:12: column 'stress' (2): not a number: "abc"
//   experiments/x.meta.json:3: char 14: malformed metadata JSON: ...
//   experiments/x.csv: too few points: 2 data rows, at least 3 needed
// i.e. "<file>[:<line>]: [<field>: ]<rule>[: <detail>]". Line 0 means "no particular line".
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

namespace calib::io {

// Which rule an input broke. Tests and the CLI switch on this; the text is for people.
enum class InputRule {
  unreadable,        // cannot open / read the file
  empty,             // no header row
  not_a_number,      // a cell that does not parse as a number
  not_finite,        // NaN or +-inf
  missing_column,    // the caller asked for a column (by name or quantity) that is absent
  ambiguous_column,  // more than one column matches a quantity request
  wrong_quantity,    // the column exists but is the wrong physical quantity for the use
  ragged_row,        // a row with a different number of cells than the header
  too_few_points,    // fewer data rows than the caller's minimum
  not_increasing,    // abscissa not strictly increasing
  unknown_unit,      // a unit string calib does not know for that quantity
  missing_unit,      // a dimensional quantity with no unit anywhere
  duplicate_column,  // two header cells with the same name
  bad_metadata,      // metadata JSON malformed or inconsistent with the CSV
  bad_card,          // a material card that violates the fixed-width layout or is incomplete
  bad_conversion,    // a test-machine curve that cannot be turned into nominal stress-strain
                     // (force without area, area <= 0, true stress outside uniaxial mode)
  bad_parameter,     // a material parameter file value outside its physical range
};

inline const char* describe(InputRule r) {
  switch (r) {
    case InputRule::unreadable: return "cannot read file";
    case InputRule::empty: return "empty file";
    case InputRule::not_a_number: return "not a number";
    case InputRule::not_finite: return "not a finite number";
    case InputRule::missing_column: return "missing column";
    case InputRule::ambiguous_column: return "ambiguous column";
    case InputRule::wrong_quantity: return "wrong quantity";
    case InputRule::ragged_row: return "ragged row";
    case InputRule::too_few_points: return "too few points";
    case InputRule::not_increasing: return "abscissa not strictly increasing";
    case InputRule::unknown_unit: return "unknown unit";
    case InputRule::missing_unit: return "missing unit";
    case InputRule::duplicate_column: return "duplicate column name";
    case InputRule::bad_metadata: return "malformed metadata JSON";
    case InputRule::bad_card: return "bad card";
    case InputRule::bad_conversion: return "cannot convert to nominal stress-strain";
    case InputRule::bad_parameter: return "bad material parameter";
  }
  return "input error";
}

class InputError : public std::runtime_error {
 public:
  // file: as the user named it (kept relative if given relative, so messages match the command
  // line); line: 1-based, 0 = none; field: e.g. "column 'stress' (2)" or "" ; detail: free text.
  InputError(std::string file, std::size_t line, std::string field, InputRule rule,
             std::string detail)
      : std::runtime_error(compose(file, line, field, rule, detail)),
        file_(std::move(file)),
        line_(line),
        field_(std::move(field)),
        rule_(rule),
        detail_(std::move(detail)) {}

  const std::string& file() const noexcept { return file_; }
  std::size_t line() const noexcept { return line_; }
  const std::string& field() const noexcept { return field_; }
  InputRule rule() const noexcept { return rule_; }
  const std::string& detail() const noexcept { return detail_; }

  // The exit code the CLI uses for input errors (sysexits-like: 1 = failure, 2 = bad input).
  static constexpr int exit_code = 2;

 private:
  static std::string compose(const std::string& file, std::size_t line, const std::string& field,
                             InputRule rule, const std::string& detail) {
    // append() rather than "a" + b: GCC 12 warns falsely (-Wrestrict, PR105329) on the latter.
    std::string s = file.empty() ? std::string("<input>") : file;
    if (line > 0) s.append(":").append(std::to_string(line));
    s.append(": ");
    if (!field.empty()) s.append(field).append(": ");
    s.append(describe(rule));
    if (!detail.empty()) s.append(": ").append(detail);
    return s;
  }

  std::string file_;
  std::size_t line_;
  std::string field_;
  InputRule rule_;
  std::string detail_;
};

// "column 'stress' (2)": the field text for CSV errors; index is 1-based as a spreadsheet shows.
inline std::string column_field(const std::string& name, std::size_t index1) {
  return "column '" + name + "' (" + std::to_string(index1) + ")";
}

}  // namespace calib::io
