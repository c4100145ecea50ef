// Cell and facet tag numbers shared by the mesh generators, the mesh files
// and the solvers, with the names case files use for them.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace anxfsi::tags
{
/// Cell tags. Fluid cells are `fluid` (parent vessel) or `sac` (aneurysm
/// lumen); solid cells are `artery` or `aneurysm` (the weak bulge wall).
enum Cell : std::int32_t
{
  fluid = 1,
  sac = 2,
  artery = 3,
  aneurysm = 4,
};

/// Facet tags. `fsi` (the lumen surface Γ_FSI) belongs to both meshes;
/// `inlet`/`outlet` to the fluid; `exterior` (traction-free outer wall) and
/// the clamped annuli to the solid.
enum Facet : std::int32_t
{
  inlet = 1,
  outlet = 2,
  fsi = 3,
  exterior = 4,
  clamp_inlet = 5,
  clamp_outlet = 6,
};

struct Named
{
  std::string_view name;
  std::int32_t value;
};

inline constexpr std::array<Named, 4> cell_names{{{"fluid", fluid},
                                                  {"sac", sac},
                                                  {"artery", artery},
                                                  {"aneurysm", aneurysm}}};
inline constexpr std::array<Named, 6> facet_names{
    {{"inlet", inlet},
     {"outlet", outlet},
     {"fsi", fsi},
     {"exterior", exterior},
     {"clamp_inlet", clamp_inlet},
     {"clamp_outlet", clamp_outlet}}};

/// True for cell tags of the fluid domain.
constexpr bool is_fluid_cell(std::int32_t tag)
{
  return tag == fluid || tag == sac;
}

/// True for facet tags that bound the fluid mesh.
constexpr bool is_fluid_facet(std::int32_t tag)
{
  return tag == inlet || tag == outlet || tag == fsi;
}

/// True for facet tags that bound the solid mesh.
constexpr bool is_solid_facet(std::int32_t tag)
{
  return tag == fsi || tag == exterior || tag == clamp_inlet ||
         tag == clamp_outlet;
}

/// The tag of a name, or nothing.
template <std::size_t N>
constexpr std::optional<std::int32_t> lookup(const std::array<Named, N>& table,
                                             std::string_view name)
{
  for (auto& entry : table)
    if (entry.name == name)
      return entry.value;
  return std::nullopt;
}

/// The name of a tag ("?" when unknown).
template <std::size_t N>
constexpr std::string_view name_of(const std::array<Named, N>& table,
                                   std::int32_t value)
{
  for (auto& entry : table)
    if (entry.value == value)
      return entry.name;
  return "?";
}
} // namespace anxfsi::tags
