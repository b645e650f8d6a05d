#include "registry/analysis_registry.hpp"

namespace linkfem {

AnalysisRegistry& AnalysisRegistry::instance() {
  static AnalysisRegistry registry;  // constructed on first use: safe during static initialisation
  return registry;
}

bool register_analysis_or_die(AnalysisFactory f) { return register_or_die(AnalysisRegistry::instance(), std::move(f)); }

}  // namespace linkfem
