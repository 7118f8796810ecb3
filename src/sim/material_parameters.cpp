// The declaration of material_parameters.hpp.
#include "ooze/material_parameters.hpp"

#include <cmath>
#include <cstdio>

namespace ooze {

bool in_range(ParameterRange range, double value) {
  if (!std::isfinite(value)) return false;
  switch (range) {
    case ParameterRange::kPositive:
      return value > 0;
    case ParameterRange::kNonNegative:
      return value >= 0;
    case ParameterRange::kUnit:
      return value >= 0 && value <= 1;
    case ParameterRange::kZeroOrAboveOne:
      return value == 0 || value > 1;
  }
  return false;
}

const char* range_text(ParameterRange range) {
  switch (range) {
    case ParameterRange::kPositive:
      return "> 0";
    case ParameterRange::kNonNegative:
      return ">= 0";
    case ParameterRange::kUnit:
      return "[0, 1]";
    case ParameterRange::kZeroOrAboveOne:
      return "0, or > 1";
  }
  return "?";
}

std::string range_requirement(ParameterRange range) {
  return std::string(range == ParameterRange::kUnit ? "must be in " : "must be ") +
         range_text(range);
}

const std::vector<MaterialParameter>& material_parameters() {
  using R = ParameterRange;
  static const std::vector<MaterialParameter> parameters = {
      {"density", &Material::density, R::kPositive, "kg/m³", "density", 100, 20000, true, "%.0f",
       "Mass density: a particle's mass is density x spacing^2. Denser fluids sink."},
      {"stiffness", &Material::stiffness, R::kNonNegative, "m²/s²", "stiffness", 1, 2000, true,
       "%.0f",
       "Pressure stiffness of double density relaxation (Alg. 2); wave speed ~ sqrt(stiffness)."},
      {"near_stiffness", &Material::near_stiffness, R::kNonNegative, "m²/s²", "near stiffness", 0,
       1000, false, "%.1f", "Near-pressure stiffness: keeps particles apart at short range."},
      {"surface_tension", &Material::surface_tension, R::kUnit, "", "surface tension", 0, 1, false,
       "%.3f", "Scales the attraction of the relaxation (1 = the paper's full cohesion)."},
      {"viscosity_linear", &Material::viscosity_linear, R::kNonNegative, "m²/s",
       "viscosity (linear)", 0, 5, true, "%.4f",
       "Linear viscosity sigma h^2 (Alg. 5): a kinematic viscosity."},
      {"viscosity_quadratic", &Material::viscosity_quadratic, R::kNonNegative, "",
       "viscosity (quadratic)", 0, 5, false, "%.3f",
       "Quadratic viscosity beta h (Alg. 5): damps fast approach."},
      {"spring_stiffness", &Material::spring_stiffness, R::kNonNegative, "m²/s²",
       "spring stiffness", 0, 500, true, "%.2f",
       "Elastic or plastic springs (Alg. 3, 4): wave speed ~ sqrt(spring stiffness)."},
      {"yield_stretch", &Material::yield_stretch, R::kUnit, "", "yield (stretch)", 0, 1, false,
       "%.3f", "Plastic springs: stretch tolerated before the rest length flows (gamma)."},
      {"yield_compress", &Material::yield_compress, R::kUnit, "", "yield (compress)", 0, 1, false,
       "%.3f", "Plastic springs: compression tolerated before the rest length flows."},
      {"plasticity_stretch", &Material::plasticity_stretch, R::kNonNegative, "1/s",
       "plasticity (stretch)", 0, 100, false, "%.2f",
       "Plastic springs: rate alpha at which the rest length flows when stretched."},
      {"plasticity_compress", &Material::plasticity_compress, R::kNonNegative, "1/s",
       "plasticity (compress)", 0, 100, false, "%.2f",
       "Plastic springs: rate at which the rest length flows when compressed."},
      {"tear_ratio", &Material::tear_ratio, R::kZeroOrAboveOne, "", "tear ratio", 0, 10, false,
       "%.2f", "Elastic springs break beyond this times their rest length; 0 = never."},
      {"friction", &Material::friction, R::kUnit, "", "friction", 0, 1, false, "%.2f",
       "Wet friction mu against walls, obstacles and bodies, per 1/30 s of contact."},
      {"stickiness", &Material::stickiness, R::kNonNegative, "1/s²", "stickiness", 0, 10000, false,
       "%.0f", "k_stick: pull towards walls, obstacles and bodies within the stick distance."},
      {"stick_distance", &Material::stick_distance, R::kNonNegative, "m", "stick distance", 0, 0.2f,
       false, "%.3f", "d_stick: the range of stickiness."},
  };
  return parameters;
}

std::string material_problem(const Material& m) {
  for (const MaterialParameter& p : material_parameters()) {
    const float value = m.*p.member;
    if (in_range(p.range, value)) continue;
    char got[32];
    std::snprintf(got, sizeof got, "%g", static_cast<double>(value));
    return std::string(p.key) + " " + range_requirement(p.range) + ", got " + got;
  }
  return "";
}

}  // namespace ooze
