#include "app/command_line.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>

#include "util/error.hpp"

namespace linkfem {

namespace {

std::string prefix(const CommandSpec& spec) { return spec.name.empty() ? "" : spec.name + ": "; }

std::vector<std::string> flag_names(const CommandSpec& spec) {
  std::vector<std::string> names;
  for (const auto& f : spec.flags) {
    names.push_back(f.name);
    if (!f.alias.empty()) names.push_back(f.alias);
  }
  return names;
}

std::string spelled(const CommandFlag& f) {
  return f.name + (f.alias.empty() ? "" : ", " + f.alias) + (f.value.empty() ? "" : " " + f.value);
}

}  // namespace

bool is_option_word(const char* w) {
  return w[0] == '-' && w[1] != '\0' && !std::isdigit(static_cast<unsigned char>(w[1])) && w[1] != '.';
}

const CommandFlag* find_flag(const CommandSpec& spec, const std::string& word) {
  for (const auto& f : spec.flags)
    if (word == f.name || (!f.alias.empty() && word == f.alias)) return &f;
  return nullptr;
}

bool parse_command_line(const CommandSpec& spec, int argc, char** argv) {
  for (int a = 1; a < argc; ++a)
    if (std::string(argv[a]) == "--help" || std::string(argv[a]) == "-h") {
      std::fputs(usage_text(spec).c_str(), stdout);
      return false;
    }
  for (int a = 1; a < argc; ++a) {
    const std::string s = argv[a];
    if (const CommandFlag* f = find_flag(spec, s)) {
      if (f->value.empty()) {
        f->set("");
        continue;
      }
      if (a + 1 >= argc) throw InputError(prefix(spec) + s + " needs a value (" + f->value + ")");
      f->set(argv[++a]);
    } else if (s.rfind("--", 0) == 0 || (is_option_word(argv[a]) && !spec.petsc)) {
      throw InputError(prefix(spec) + "unknown option '" + s + "'" + did_you_mean(s, flag_names(spec)) +
                       " (usage: " + spec.synopsis + ")");
    } else if (is_option_word(argv[a])) {
      if (a + 1 < argc && !is_option_word(argv[a + 1])) {
        const std::string value = argv[++a];
        spec.petsc(s, &value);
      } else {
        spec.petsc(s, nullptr);
      }
    } else if (spec.positional) {
      spec.positional(s);
    } else {
      throw InputError(prefix(spec) + "unexpected argument '" + s + "' (usage: " + spec.synopsis + ")");
    }
  }
  return true;
}

std::string default_number(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", x);
  return b;
}

std::string flag_lines(const std::vector<CommandFlag>& flags) {
  size_t width = 0;
  for (const auto& f : flags) width = std::max(width, spelled(f).size());
  std::string s;
  for (const auto& f : flags) {
    const std::string left = spelled(f);
    s += "  " + left + std::string(width + 2 - left.size(), ' ') + f.doc +
         (f.default_text.empty()        ? ""
          : f.default_text == "required" ? " (required)"
                                         : " (default " + f.default_text + ")") +
         "\n";
  }
  return s;
}

std::string usage_text(const CommandSpec& spec) {
  return "usage: " + spec.synopsis + "\n" + spec.summary + "\n" + flag_lines(spec.flags) + spec.notes;
}

std::string table_cell(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out.empty() ? "—" : out;
}

std::string flags_markdown(const CommandSpec& spec) {
  std::string s = "`" + spec.synopsis + "`\n\n" + spec.summary + "\n\n";
  s += "| option | value | default | meaning |\n|---|---|---|---|\n";
  for (const auto& f : spec.flags)
    s += "| `" + f.name + "`" + (f.alias.empty() ? "" : ", `" + f.alias + "`") + " | " + table_cell(f.value) + " | " +
         table_cell(f.default_text) + " | " + table_cell(f.doc) + " |\n";
  return s + (spec.notes.empty() ? "" : "\n```text\n" + spec.notes + "```\n");
}

CommandText describe(const CommandSpec& spec) {
  return {spec.synopsis, spec.summary, usage_text(spec), flags_markdown(spec)};
}

}  // namespace linkfem
