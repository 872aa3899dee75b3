#include "sidecar.hpp"

namespace haptictwin::app {

std::string jsonString(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (static_cast<unsigned char>(c) >= 0x20) o += c;
  }
  return o + "\"";
}

void writeSidecarJson(std::ostream& out, const Sidecar& s, const SessionSummary& summary,
                      const std::string& extra) {
  out.precision(17);
  out << "{\n  \"job\": " << jsonString(s.job)
      << ",\n  \"defined_at\": " << jsonString(s.defined_at)
      << ",\n  \"model_file\": " << jsonString(s.model_file)
      << ",\n  \"model_sha256\": " << jsonString(s.model_sha256)
      << ",\n  \"input\": " << jsonString(s.input)
      << ",\n  \"input_sha256\": " << jsonString(s.input_sha256)
      << ",\n  \"input_kind\": " << jsonString(s.input_kind)
      << ",\n  \"interpolation\": " << jsonString(s.interpolation) << ",\n  \"dt_s\": " << s.dt_s
      << ",\n  \"q0\": [";
  for (int i = 0; i < s.q0.size(); ++i) out << (i ? ", " : "") << s.q0[i];
  const TwinParameters& p = s.params;
  out << "],\n  \"parameters\": {\"m_main_kg\": " << p.m_main_kg
      << ", \"I_main_kgm2\": " << p.I_main_kgm2 << ", \"m_other_kg\": " << p.m_other_kg
      << ", \"I_other_kgm2\": " << p.I_other_kgm2 << ", \"d_joint\": " << p.d_joint
      << ", \"d_cart_p_Nspm\": " << p.d_cart_p_Nspm
      << ", \"d_cart_theta_Nmsprad\": " << p.d_cart_theta_Nmsprad
      << ", \"X_HR\": " << jsonString(s.X_HR) << ", \"X_EF\": " << jsonString(s.X_EF)
      << "},\n  \"settings\": {";
  bool first = true;
  for (const auto& [k, v] : s.settings) {
    out << (first ? "" : ", ") << jsonString(k) << ": " << jsonString(v);
    first = false;
  }
  out << "},\n  \"outputs\": [";
  for (size_t i = 0; i < s.outputs.size(); ++i) {
    out << (i ? ", " : "") << jsonString(s.outputs[i]);
  }
  out << "],\n";
  if (!extra.empty()) out << extra << ",\n";
  out << "  \"summary\": ";
  summary.printJson(out);
  out << "}\n";
}

}  // namespace haptictwin::app
