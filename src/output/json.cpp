#include "output/json.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace linkfem {

std::string json_quote(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    switch (c) {
      case '"': o += "\\\""; break;
      case '\\': o += "\\\\"; break;
      case '\n': o += "\\n"; break;
      case '\t': o += "\\t"; break;
      case '\r': o += "\\r"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          o += buf;
        } else {
          o += c;
        }
    }
  }
  return o + "\"";
}

std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

void JsonWriter::separator() {
  if (first_.empty()) return;
  if (!first_.back()) out_ << ",";
  out_ << "\n" << std::string(2 * depth(), ' ');
  first_.back() = false;
}

void JsonWriter::key(const std::string& k) {
  separator();
  if (!k.empty()) out_ << json_quote(k) << ": ";
}

JsonWriter& JsonWriter::begin_object(const std::string& k) {
  key(k);
  out_ << "{";
  first_.push_back(true);
  return *this;
}

JsonWriter& JsonWriter::end_object() {
  const bool empty = first_.back();
  first_.pop_back();
  if (!empty) out_ << "\n" << std::string(2 * depth(), ' ');
  out_ << "}";
  if (first_.empty()) out_ << "\n";
  return *this;
}

JsonWriter& JsonWriter::begin_array(const std::string& k) {
  key(k);
  out_ << "[";
  first_.push_back(true);
  return *this;
}

JsonWriter& JsonWriter::end_array() {
  const bool empty = first_.back();
  first_.pop_back();
  if (!empty) out_ << "\n" << std::string(2 * depth(), ' ');
  out_ << "]";
  return *this;
}

JsonWriter& JsonWriter::value(const std::string& k, double v) { key(k); out_ << json_number(v); return *this; }
JsonWriter& JsonWriter::value(const std::string& k, long v) { key(k); out_ << v; return *this; }
JsonWriter& JsonWriter::value(const std::string& k, const std::string& v) { key(k); out_ << json_quote(v); return *this; }
JsonWriter& JsonWriter::value(const std::string& k, bool v) { key(k); out_ << (v ? "true" : "false"); return *this; }

JsonWriter& JsonWriter::value(const std::string& k, const Eigen::MatrixXd& m) {
  key(k);
  out_ << "[";
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    out_ << (i ? ", [" : "[");
    for (Eigen::Index j = 0; j < m.cols(); ++j) out_ << (j ? ", " : "") << json_number(m(i, j));
    out_ << "]";
  }
  out_ << "]";
  return *this;
}

JsonWriter& JsonWriter::vector(const std::string& k, const Eigen::VectorXd& v) {
  key(k);
  out_ << "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) out_ << (i ? ", " : "") << json_number(v[i]);
  out_ << "]";
  return *this;
}

void write_file_atomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw std::runtime_error("cannot write " + tmp);
    f << text;
    f.flush();
    if (!f) throw std::runtime_error("error while writing " + tmp);
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace linkfem
