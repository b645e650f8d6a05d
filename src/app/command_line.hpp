#pragma once
/// The flags of a subcommand, declared once: the parser applies them through
/// their setters, and --help and the reference (docs/deck-reference.md) print
/// the same declarations, so a flag cannot be parsed without being documented.
#include <functional>
#include <string>
#include <vector>

namespace linkfem {

struct CommandFlag {
  std::string name;          ///< "--n"
  std::string value;         ///< the value's placeholder ("N"); empty: a flag without a value
  std::string default_text;  ///< what applies without it; "required": must be given; empty: nothing
  std::string doc;           ///< what it does, with the values it accepts
  std::function<void(const std::string&)> set;  ///< applies the value ("" for a flag without one)
  std::string alias = {};    ///< a second spelling ("--output" of "-o")
};

struct CommandSpec {
  std::string name;      ///< "pack": the prefix of its error messages ("" for the deck command)
  std::string synopsis;  ///< "linkfem pack --n N --seed S ..."
  std::string summary;   ///< one line for `linkfem --help`
  std::vector<CommandFlag> flags;
  std::string notes;     ///< lines after the flags, in --help and in the reference
  /// Single-dash words (PETSc and -linkfem_* options) and their value (nullptr: none);
  /// without it such a word is refused.
  std::function<void(const std::string& option, const std::string* value)> petsc = {};
  /// Words that are not options (the deck); without it such a word is refused.
  std::function<void(const std::string&)> positional = {};
};

/// Applies argv[1..argc) to the setters of `spec`. Returns false when --help or
/// -h was given (the usage is then printed on stdout and nothing else applied).
/// Throws InputError for an unknown flag (with a suggestion) or a missing value.
bool parse_command_line(const CommandSpec& spec, int argc, char** argv);

/// The declaration `word` names (by name or alias), or nullptr.
const CommandFlag* find_flag(const CommandSpec& spec, const std::string& word);

/// A word that names an option; a negative number is a value, as PETSc reads it.
bool is_option_word(const char* w);

/// One aligned line per flag: its spelling, what it does, its default.
std::string flag_lines(const std::vector<CommandFlag>& flags);

/// --help: the synopsis, one line per flag (with its default), the notes.
std::string usage_text(const CommandSpec& spec);

/// The reference: the synopsis, a table of the flags, the notes (as --help prints them).
std::string flags_markdown(const CommandSpec& spec);

/// A default value as the tables print it ("%g").
std::string default_number(double x);

/// What a subcommand's declarations say of it, for `linkfem --help` and the reference.
struct CommandText {
  std::string synopsis, summary;
  std::string help;      ///< usage_text()
  std::string markdown;  ///< flags_markdown()
};
CommandText describe(const CommandSpec& spec);

/// `text` as a markdown table cell: '|' escaped, "—" when empty.
std::string table_cell(const std::string& text);

}  // namespace linkfem
