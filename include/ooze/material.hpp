// Material parameters of Clavet et al. 2005, expressed in SI units so that a
// material behaves the same whatever the interaction radius h, the time step or
// the substep count. docs/MODEL.md gives each conversion from the paper.
#pragma once

#include <string>
#include <vector>

namespace ooze {

// How a material uses springs (paper section 5).
enum class SpringMode {
  kNone,     // a plain fluid
  kElastic,  // springs made once, when a particle is born, with fixed rest length (5.1)
  kPlastic,  // springs made with every neighbour, rest length yields and flows (5.2)
};

struct Color {
  float r = 0.2f, g = 0.4f, b = 0.9f;
};

struct Material {
  std::string name = "water";
  Color color;

  // Mass density in kg/m^3. A particle's mass is density * spacing^2 (per metre
  // of depth), so denser fluids sink through lighter ones (MODEL.md section 4).
  float density = 1000.0f;

  // Double density relaxation (Alg. 2). Pressure stiffness k and near-pressure
  // stiffness k_near, in m^2/s^2: the solver uses k = stiffness / (h * rho0_kernel),
  // which keeps the pressure wave speed, about sqrt(stiffness), independent of h.
  float stiffness = 150.0f;
  float near_stiffness = 62.5f;

  // Surface tension factor in [0, 1]: scales the attraction of a pair's
  // relaxation displacement (when D_ij < 0), not its repulsion, so the rest
  // spacing is unchanged. 1 is the paper's cohesion, which at sandbox scale makes
  // a metre of water hold together like gel; water uses much less.
  float surface_tension = 0.08f;

  // Viscosity impulses (Alg. 5). Linear term sigma = viscosity_linear / h^2
  // (viscosity_linear in m^2/s, a kinematic viscosity), quadratic term
  // beta = viscosity_quadratic / h (viscosity_quadratic dimensionless), each
  // scaled by the lattice moment of its impulse at h = 3 spacings over the one
  // at the scene's ratio, so more neighbours do not make a fluid thicker.
  float viscosity_linear = 0.0005f;
  float viscosity_quadratic = 0.05f;

  // Springs (Alg. 3 and 4). spring_stiffness in m^2/s^2, like stiffness: about
  // the square of the elastic wave speed. The solver's k_spring of Alg. 3 is
  // 2 spring_stiffness / sum_j (1 - q_j) r_j^2 over the rest lattice, so the
  // material is as stiff at any h and spacing (MODEL.md section 6).
  SpringMode springs = SpringMode::kNone;
  float spring_stiffness = 0.0f;
  // Plasticity (5.2): yield ratio gamma (dimensionless, tolerated deformation as a
  // fraction of rest length) and rate alpha (1/s), separately for stretch and compression.
  float yield_stretch = 0.0f;
  float yield_compress = 0.0f;
  float plasticity_stretch = 0.0f;
  float plasticity_compress = 0.0f;
  // Elastic springs break when stretched beyond tear_ratio times their rest
  // length (0 = never). Plastic springs are removed when their rest length exceeds h.
  float tear_ratio = 0.0f;

  // Particle-surface interaction (6.1, 6.2): wet friction mu in [0, 1] (0 slip,
  // 1 no slip), stickiness k_stick in 1/s^2 and its range d_stick in m.
  float friction = 0.1f;
  float stickiness = 0.0f;
  float stick_distance = 0.02f;
};

// The built-in materials, in the sandbox's order of increasing density except
// the spring materials at the end: water, oil, mercury, honey, slime, jelly, clay.
const std::vector<Material>& builtin_materials();

// The built-in material called name, or nullptr.
const Material* find_builtin_material(const std::string& name);

}  // namespace ooze
