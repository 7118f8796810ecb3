// Every number parameter of a Material, declared once: its key, range, unit,
// the sandbox panel's slider and tooltip. The scene schema and writer, the
// panel, the state file and the World's validation all go through this
// table, and tests/material_parameters_test.cpp checks that docs/SCENES.md
// lists exactly these (docs/ARCHITECTURE.md, "A material parameter"). The
// defaults are Material's member initialisers; the solver's constants are
// derived from them in rebuild_derived (world.cpp, MODEL.md section 3).
#pragma once

#include <string>
#include <vector>

#include "ooze/material.hpp"

namespace ooze {

// The values a parameter may take (always finite).
enum class ParameterRange {
  kPositive,        // > 0
  kNonNegative,     // >= 0
  kUnit,            // [0, 1]
  kZeroOrAboveOne,  // 0, or > 1
};
bool in_range(ParameterRange range, double value);
// As docs/SCENES.md writes it: "> 0", ">= 0", "[0, 1]", "0, or > 1".
const char* range_text(ParameterRange range);
// As messages say it, the scene's among them: "must be > 0", "must be in [0, 1]", ...
std::string range_requirement(ParameterRange range);

struct MaterialParameter {
  const char* key;  // in scene files, --set and state files
  float Material::*member;
  ParameterRange range;
  const char* unit;  // SI, as the docs write it; "" when dimensionless
  // The sandbox panel: its label, slider bounds, number format and tooltip.
  const char* label;
  float slider_min, slider_max;
  bool logarithmic;
  const char* number_format;  // printf format of the number alone
  const char* help;
};

// In the order the docs and the panel list them.
const std::vector<MaterialParameter>& material_parameters();

// "" when every parameter of m is in its range; else the first that is not,
// as "<key> must be ..., got <value>".
std::string material_problem(const Material& m);

}  // namespace ooze
