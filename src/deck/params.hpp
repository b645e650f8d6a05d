#pragma once
/// Declared parameters (MOOSE validParams-like): a class declares what its deck
/// record may hold; parse_record() checks a Record against the declaration once,
/// with file:line:col errors; constructors then read validated values.
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "deck/record.hpp"

namespace linkfem {

enum class ParamType { Real, Int, String, Word, Flag };

struct ParamDecl {
  std::string name;
  ParamType type = ParamType::Real;
  int count = 1;                      ///< number of values (Flag: 0)
  bool required = false;
  std::vector<double> default_numbers;  ///< Real/Int default (size == count)
  std::string default_text;           ///< String/Word default
  bool has_default = false;
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;
  std::vector<std::string> choices;   ///< allowed words (Word type)
  std::string doc;
};

class ParamValues;

/// A parameter declaration list, built with chained calls:
///   spec.real("kn", "normal stiffness k_N [Pa]").positive();
///   spec.real("ratio", "interaction ratio I_R").min(1.0).value(1.0);
class ParamSpec {
 public:
  class Ref {  // fluent modifier of the last declared parameter
   public:
    Ref(ParamDecl& d) : d_(d) {}
    Ref& required() { d_.required = true; return *this; }
    Ref& value(double v) { d_.default_numbers.assign(d_.count, v); d_.has_default = true; return *this; }
    Ref& values(std::vector<double> v) { d_.default_numbers = std::move(v); d_.has_default = true; return *this; }
    Ref& text(std::string v) { d_.default_text = std::move(v); d_.has_default = true; return *this; }
    Ref& min(double v) { d_.min = v; d_.min_exclusive = false; return *this; }
    Ref& positive() { d_.min = 0; d_.min_exclusive = true; return *this; }
    Ref& max(double v) { d_.max = v; return *this; }
   private:
    ParamDecl& d_;
  };

  Ref real(const std::string& name, const std::string& doc, int count = 1);
  Ref integer(const std::string& name, const std::string& doc, int count = 1);
  Ref string(const std::string& name, const std::string& doc);
  Ref word(const std::string& name, std::vector<std::string> choices, const std::string& doc);
  Ref flag(const std::string& name, const std::string& doc);

  /// A cross-parameter check, run once after all values are parsed.
  /// It throws InputError (use ParamValues::error()).
  void check(std::function<void(const ParamValues&)> fn) { checks_.push_back(std::move(fn)); }

  const std::vector<ParamDecl>& decls() const { return decls_; }
  const ParamDecl* find(const std::string& name) const;
  std::vector<std::string> names() const;
  const std::vector<std::function<void(const ParamValues&)>>& checks() const { return checks_; }

  /// One line per parameter: name, type, default or "required", doc.
  std::string describe(const std::string& indent = "  ") const;

 private:
  Ref add(ParamDecl d);
  std::vector<ParamDecl> decls_;
  std::vector<std::function<void(const ParamValues&)>> checks_;
};

/// Validated values of one record. Accessors throw std::logic_error when asked
/// for an undeclared name (a programming error, not an input error).
class ParamValues {
 public:
  bool has(const std::string& name) const;     ///< given in the deck or defaulted
  bool given(const std::string& name) const;   ///< written in the deck
  double real(const std::string& name) const;
  std::vector<double> reals(const std::string& name) const;
  long integer(const std::string& name) const;
  std::vector<long> integers(const std::string& name) const;
  const std::string& string(const std::string& name) const;  ///< String or Word
  bool flag(const std::string& name) const;
  /// Where a value was written (the record's location if defaulted).
  SourceLoc loc(const std::string& name) const;
  /// An InputError pointing at a parameter (or at the record if name is empty).
  InputError error(const std::string& name, const std::string& message) const;

  const SourceLoc& record_loc() const { return record_loc_; }
  const std::string& keyword() const { return keyword_; }
  std::optional<long> id() const { return id_; }
  const std::string& type() const { return type_; }            ///< "" if none
  const std::vector<double>& positional() const { return positional_; }
  /// "Material 1 (LinkElastic)": how messages name the record.
  std::string record_name() const;

  // filled by parse_record
  struct Entry {
    std::vector<double> numbers;
    std::string text;
    bool given = false;
    SourceLoc loc;
  };
  SourceLoc record_loc_;
  std::string keyword_;
  std::optional<long> id_;
  std::string type_;
  std::vector<double> positional_;
  std::map<std::string, Entry> entries_;  ///< given or defaulted values
  std::map<std::string, ParamType> types_;  ///< every declared name (absent ones too)

 private:
  const Entry& entry(const std::string& name) const;
};

/// What a record looks like before its key/value part.
struct RecordShape {
  bool id = false;          ///< `Keyword ID ...` (a non-negative integer)
  bool type = false;        ///< `Keyword [ID] TypeName ...` (a word)
  int positional_min = 0;   ///< numbers right after keyword/id/type (e.g. `Cell 10 10 10`)
  int positional_max = 0;
};

/// Parse one record against its declaration. spec_for(type) returns the
/// declaration for the record's type word (or ignores it when shape.type is
/// false) and throws InputError for an unknown type. Errors: unknown key (with
/// a suggestion), wrong count or type of values, out of range, NaN/inf,
/// duplicate key, missing required key, failed cross-checks.
ParamValues parse_record(const Record& rec, const RecordShape& shape,
                         const std::function<const ParamSpec&(const Token& type)>& spec_for);

/// Convenience for records without a type word.
ParamValues parse_record(const Record& rec, const RecordShape& shape, const ParamSpec& spec);

}  // namespace linkfem
