#include "sidecar.hpp"

#include <fstream>
#include <sstream>

#include "haptictwin/util/sha256.hpp"

namespace haptictwin::app {

void writeSidecarJson(std::ostream& out, const Sidecar& s, const SessionSummary& summary,
                      const std::string& extra) {
  out.precision(17);
  out << "{\n  \"job\": " << quoteJson(s.job) << ",\n  \"defined_at\": " << quoteJson(s.defined_at)
      << ",\n  \"model_file\": " << quoteJson(s.model_file)
      << ",\n  \"model_sha256\": " << quoteJson(s.model_sha256)
      << ",\n  \"input\": " << quoteJson(s.input)
      << ",\n  \"input_sha256\": " << quoteJson(s.input_sha256)
      << ",\n  \"input_kind\": " << quoteJson(s.input_kind)
      << ",\n  \"interpolation\": " << quoteJson(s.interpolation) << ",\n  \"dt_s\": " << s.dt_s
      << ",\n  \"q0\": [";
  for (int i = 0; i < s.q0.size(); ++i) out << (i ? ", " : "") << s.q0[i];
  const TwinParameters& p = s.params;
  out << "],\n  \"parameters\": {\"m_main_kg\": " << p.m_main_kg
      << ", \"I_main_kgm2\": " << p.I_main_kgm2 << ", \"m_other_kg\": " << p.m_other_kg
      << ", \"I_other_kgm2\": " << p.I_other_kgm2 << ", \"d_joint\": " << p.d_joint
      << ", \"d_cart_p_Nspm\": " << p.d_cart_p_Nspm
      << ", \"d_cart_theta_Nmsprad\": " << p.d_cart_theta_Nmsprad
      << ", \"X_HR\": " << quoteJson(s.X_HR) << ", \"X_EF\": " << quoteJson(s.X_EF)
      << "},\n  \"settings\": {";
  bool first = true;
  for (const auto& [k, v] : s.settings) {
    out << (first ? "" : ", ") << quoteJson(k) << ": " << quoteJson(v);
    first = false;
  }
  out << "},\n  \"outputs\": [";
  for (size_t i = 0; i < s.outputs.size(); ++i) {
    out << (i ? ", " : "") << quoteJson(s.outputs[i]);
  }
  out << "],\n";
  if (!s.output_sha256.empty())
    out << "  \"output_sha256\": " << quoteJson(s.output_sha256) << ",\n";
  if (!extra.empty()) out << extra << ",\n";
  out << "  \"summary\": ";
  summary.printJson(out);
  out << "}\n";
}

bool sidecarVouchesFor(const std::string& sidecar_path, const std::string& csv_path) {
  std::ifstream in(sidecar_path, std::ios::binary);
  if (!in) return false;
  std::ostringstream text;
  text << in.rdbuf();
  const std::string key = "\"output_sha256\": \"";
  const std::string& json = text.str();
  const auto at = json.find(key);
  if (at == std::string::npos) return false;
  try {
    return json.compare(at + key.size(), 64, sha256HexOfFile(csv_path)) == 0;
  } catch (const std::exception&) {
    return false;  // no CSV
  }
}

}  // namespace haptictwin::app
