#pragma once
/// A minimal JSON writer for result files: objects, arrays, numbers (round-trip
/// precision; NaN/inf written as null), strings, Eigen matrices as nested arrays.
#include <Eigen/Core>
#include <sstream>
#include <string>
#include <vector>

namespace linkfem {

class JsonWriter {
 public:
  JsonWriter& begin_object(const std::string& key = "");
  JsonWriter& end_object();
  JsonWriter& begin_array(const std::string& key = "");
  JsonWriter& end_array();
  JsonWriter& value(const std::string& key, double v);
  JsonWriter& value(const std::string& key, long v);
  JsonWriter& value(const std::string& key, int v) { return value(key, long(v)); }
  JsonWriter& value(const std::string& key, const std::string& v);
  JsonWriter& value(const std::string& key, const char* v) { return value(key, std::string(v)); }
  JsonWriter& value(const std::string& key, bool v);
  JsonWriter& value(const std::string& key, const Eigen::MatrixXd& m);  ///< rows as arrays
  JsonWriter& vector(const std::string& key, const Eigen::VectorXd& v);
  std::string str() const { return out_.str(); }

 private:
  void key(const std::string& k);
  void separator();
  std::ostringstream out_;
  std::vector<bool> first_;  ///< per open container: nothing written yet
  int depth() const { return int(first_.size()); }
};

/// "value" with JSON string escapes.
std::string json_quote(const std::string& s);
/// Number with 17 significant digits, or null for NaN/inf.
std::string json_number(double v);

/// Write text to path atomically (path.tmp, then rename): a crash never leaves a half file.
void write_file_atomic(const std::string& path, const std::string& text);

}  // namespace linkfem
