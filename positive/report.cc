#include "positive/report.h"

#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace bagflow::positive {
namespace {

std::string FormatVector(const Eigen::VectorXd& v) {
  std::string out = "(";
  for (int i = 0; i < v.size(); ++i) out += fmt::format("{}{:.6g}", i > 0 ? ", " : "", v[i]);
  return out + ")";
}

std::string FormatSet(const std::vector<Complex>& values) {
  std::string out = "{";
  for (std::size_t i = 0; i < values.size(); ++i) out += (i > 0 ? ", " : "") + FormatComplex(values[i]);
  return out + "}";
}

std::string ClassOf(Complex z, const ReachabilityReport& report) {
  const SpectralPartition& s = report.spectrum;
  for (const Complex& w : s.sigma_rho) {
    if (w == z) return "sigma^rho(A) = spec(A1)";
  }
  for (const Complex& w : s.sigma_rho_a2) {
    if (w == z) return "sigma^-(A) = spec(A2), on |lambda| = rho(A2)";
  }
  return "sigma^-(A) = spec(A2)";
}

std::string Generators(const ReachsetVerdict& v) {
  std::string out;
  for (int i : v.extreme_powers) out += fmt::format("{}A^{} b", out.empty() ? "" : ", ", i);
  for (int j : v.extreme_limits) out += fmt::format("{}A_f,{} b", out.empty() ? "" : ", ", j);
  return out;
}

std::string FormatVerdict(std::string_view name, std::string_view k_name, const ReachsetVerdict& v) {
  std::string out = fmt::format("{:<13} {}  [{}]\n", name, ToString(v.polyhedrality), v.decided_by);
  const std::string k = v.vertex_number ? fmt::format("{} = {}", k_name, *v.vertex_number)
                        : v.polyhedrality == Polyhedrality::kNotPolyhedral
                            ? fmt::format("no {}", k_name)
                            : fmt::format("{} not found", k_name);
  out += fmt::format("{:<13} {} ({}", "", k, v.search);
  if (v.vertex_number) out += fmt::format("; A^k b is {:.1e} from its limit direction", v.limit_distance);
  out += ")\n";
  if (v.generator_steps > 0) {
    out += fmt::format("{:<13} extreme generators (of the cone on {} steps): {}\n", "", v.generator_steps,
                       Generators(v));
  }
  return out;
}

std::string FormatRecursion(const std::optional<PositiveRecursion>& recursion, const std::string& note) {
  if (!recursion) return fmt::format("positive recursion: {}\n", note);
  std::string terms;
  for (int i = 0; i < recursion->coefficients.size(); ++i) {
    if (recursion->coefficients[i] == 0.0) continue;
    terms += fmt::format("{}{:.6g} A^{}", terms.empty() ? "" : " + ", recursion->coefficients[i], i);
  }
  return fmt::format("positive recursion: A^{} = {} (relative residual {:.2g})\n", recursion->degree,
                     terms.empty() ? "0" : terms, recursion->relative_residual);
}

std::string FormatHeader(const ReachabilityReport& r) {
  const ReachabilityOptions& o = r.options;
  std::string out = fmt::format("system: n = {}, x(t+1) = A x(t) + b u(t), u >= 0, x(0) = 0\n", r.n);
  out += fmt::format(
      "tolerances: modulus {:g} (relative to rho(A)), angle {:g} rad, root-of-unity order <= {}, LP "
      "membership "
      "residual {:g}, rank {:g}; search bound N = {}\n",
      o.spectral.modulus_tol, o.spectral.angle_tol_rad, o.spectral.max_root_of_unity_order,
      o.cone.membership_tol, o.rank_tol, o.max_steps);
  if (r.cyclic.irreducible) {
    const int h = r.cyclic.index_of_cyclicity;
    out += fmt::format("A: irreducible, index of cyclicity h = {}{}\n", h, h == 1 ? " (primitive)" : "");
  } else {
    out += "A: reducible\n";
  }
  out += "spectrum (by modulus):\n";
  for (const Complex& z : r.spectrum.spectrum) {
    out += fmt::format("  {:<26} |lambda| = {:<10.6g} {}\n", FormatComplex(z), std::abs(z), ClassOf(z, r));
  }
  out += fmt::format("rho(A) = {:.6g}, sigma^rho(A) = {}, rho(A2) = {:.6g}, sigma^rho(A2) = {}\n",
                     r.spectrum.spectral_radius, FormatSet(r.spectrum.sigma_rho), r.spectrum.rho_a2,
                     FormatSet(r.spectrum.sigma_rho_a2));
  out += fmt::format("rank conmat_{}(A, b) = {}{}\n", r.n, r.conmat_rank,
                     r.full_rank ? " (full)" : " (deficient)");
  if (r.b_in_frobenius_cone) {
    out += fmt::format("Thm 5.16 premise b in cone(v_f,0 ... v_f,h-1): {}\n",
                       *r.b_in_frobenius_cone ? "yes" : "no");
  }
  return out;
}

std::string FormatTarget(const TargetResult& r, int index, int horizon) {
  std::string out = fmt::format("  p{} = {}: {}\n", index + 1, FormatVector(r.target), r.status);
  if (r.reachable) {
    out += fmt::format("      u(0..{}) = {}\n", r.min_steps - 1, FormatVector(r.inputs));
    out += fmt::format("      LP (5.30) on conmat_{}: x = {}, 1'x = {:.6g}\n", horizon,
                       FormatVector(r.lp_coefficients), r.lp_coefficients.sum());
  }
  if (r.simplicial) {
    out += fmt::format("      Prop. 5.18: {} of C({}, {}) = {} simplicial subcones give a vertex x >= 0",
                       r.simplicial->solutions.size(), horizon, r.target.size(), r.simplicial->subsets);
    out += r.simplicial->solutions.empty()
               ? "\n"
               : fmt::format(", least 1'x = {:.6g}\n", r.simplicial->min_one_norm);
  }
  return out;
}

std::string FormatTargets(const TargetReport& t) {
  std::string out = fmt::format("targets ({}, horizon N = {}{}):\n", ToString(t.kind), t.horizon,
                                t.horizon_is_vertex_number ? " = k_vert" : ", the search bound");
  for (std::size_t i = 0; i < t.targets.size(); ++i)
    out += FormatTarget(t.targets[i], static_cast<int>(i), t.horizon);
  for (const std::string& warning : t.warnings) out += "warning: " + warning + "\n";
  return out + "verdict: " + t.verdict + "\n";
}

nlohmann::json ToJson(const std::vector<Complex>& values) {
  nlohmann::json out = nlohmann::json::array();
  for (const Complex& z : values) out.push_back({z.real(), z.imag()});
  return out;
}

nlohmann::json ToJson(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

nlohmann::json ToJson(const ReachsetVerdict& v) {
  nlohmann::json out{
      {"polyhedrality", ToString(v.polyhedrality)},
      {"decided_by", v.decided_by},
      {"search", v.search},
      {"limit_distance", std::isnan(v.limit_distance) ? nlohmann::json() : nlohmann::json(v.limit_distance)},
      {"generator_steps", v.generator_steps},
      {"extreme_powers", v.extreme_powers},
      {"extreme_limits", v.extreme_limits}};
  out["vertex_number"] = v.vertex_number ? nlohmann::json(*v.vertex_number) : nlohmann::json();
  return out;
}

nlohmann::json ToJson(const TargetReport& t) {
  nlohmann::json targets = nlohmann::json::array();
  for (const TargetResult& r : t.targets) {
    nlohmann::json item{{"target", ToJson(r.target)}, {"reachable", r.reachable}, {"status", r.status}};
    if (r.reachable) {
      item["min_steps"] = r.min_steps;
      item["inputs"] = ToJson(r.inputs);
      item["lp_coefficients"] = ToJson(r.lp_coefficients);
    }
    if (r.in_reachset_inf) item["in_reachset_inf"] = *r.in_reachset_inf;
    if (r.simplicial) {
      item["simplicial_solutions"] = r.simplicial->solutions.size();
      item["simplicial_min_one_norm"] = r.simplicial->min_one_norm;
    }
    targets.push_back(item);
  }
  return {{"kind", ToString(t.kind)},
          {"horizon", t.horizon},
          {"horizon_is_vertex_number", t.horizon_is_vertex_number},
          {"reachable_in_finite_time", t.reachable_in_finite_time},
          {"steps_for_set", t.steps_for_set},
          {"almost_reachable", t.almost_reachable},
          {"verdict", t.verdict},
          {"warnings", t.warnings},
          {"targets", targets}};
}

nlohmann::json TolerancesJson(const ReachabilityOptions& o) {
  return {{"modulus_tol", o.spectral.modulus_tol},
          {"angle_tol_rad", o.spectral.angle_tol_rad},
          {"max_root_of_unity_order", o.spectral.max_root_of_unity_order},
          {"membership_tol", o.cone.membership_tol},
          {"rank_tol", o.rank_tol},
          {"max_steps", o.max_steps}};
}

}  // namespace

std::string FormatReport(const ReachabilityReport& report, const std::optional<TargetReport>& targets) {
  std::string out = FormatHeader(report);
  out += FormatVerdict("Reachset_f:", "k_vert", report.finite);
  out += FormatVerdict("Reachset_inf:", "k_vert_inf", report.infinite);
  out += FormatRecursion(report.recursion, report.recursion_note);
  for (const std::string& warning : report.warnings) out += "warning: " + warning + "\n";
  if (targets) out += FormatTargets(*targets);
  return out;
}

std::string ReportToJson(const ReachabilityReport& report, const std::optional<TargetReport>& targets) {
  nlohmann::json out;
  out["n"] = report.n;
  out["tolerances"] = TolerancesJson(report.options);
  out["irreducible"] = report.cyclic.irreducible;
  out["index_of_cyclicity"] = report.cyclic.index_of_cyclicity;
  out["spectrum"] = ToJson(report.spectrum.spectrum);
  out["spectral_radius"] = report.spectrum.spectral_radius;
  out["sigma_rho"] = ToJson(report.spectrum.sigma_rho);
  out["sigma_minus"] = ToJson(report.spectrum.sigma_minus);
  out["rho_a2"] = report.spectrum.rho_a2;
  out["sigma_rho_a2"] = ToJson(report.spectrum.sigma_rho_a2);
  out["conmat_rank"] = report.conmat_rank;
  out["b_in_frobenius_cone"] =
      report.b_in_frobenius_cone ? nlohmann::json(*report.b_in_frobenius_cone) : nlohmann::json();
  const std::optional<Complex>& positive = report.a2_positive_eigenvalue;
  out["a2_positive_eigenvalue"] =
      positive ? nlohmann::json({positive->real(), positive->imag()}) : nlohmann::json();
  if (report.thm513.applicable) {
    const RecursionConditions& c = report.thm513.conditions;
    out["thm513"] = {{"c1", c.c1},          {"c2", c.c2},           {"c3", c.c3},
                     {"c4", c.c4},          {"order_d", c.order_d}, {"lemma523_m", report.thm513.lemma523_m},
                     {"failure", c.failure}};
  }
  out["reachset_f"] = ToJson(report.finite);
  out["reachset_inf"] = ToJson(report.infinite);
  if (report.recursion) {
    out["positive_recursion"] = {{"degree", report.recursion->degree},
                                 {"coefficients", ToJson(report.recursion->coefficients)},
                                 {"relative_residual", report.recursion->relative_residual}};
  } else {
    out["positive_recursion"] = nullptr;
  }
  out["positive_recursion_note"] = report.recursion_note;
  out["warnings"] = report.warnings;
  if (targets) out["targets"] = ToJson(*targets);
  return out.dump(2) + "\n";
}

}  // namespace bagflow::positive
