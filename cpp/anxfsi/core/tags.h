// Cell and facet tag numbers shared by the mesh generators, the mesh files
// and the solvers, with the names case files use for them.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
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

/// Outlets: `outlet_1` ... `outlet_n`. outlet_1 is the `outlet` tag (the
/// single outlet of the benchmark meshes); outlet_k, k >= 2, is tag
/// first_extra_outlet + k - 2 (102, 103, ...), clear of the tags above.
inline constexpr std::int32_t first_extra_outlet = 102;
inline constexpr int max_outlets = 999;

/// The facet tag of outlet k (k >= 1).
constexpr std::int32_t outlet_tag(int k)
{
  return k == 1 ? outlet : first_extra_outlet + (k - 2);
}

/// True for the facet tag of any outlet.
constexpr bool is_outlet(std::int32_t tag)
{
  return tag == outlet || (tag >= first_extra_outlet &&
                           tag < first_extra_outlet + max_outlets - 1);
}

/// The outlet number k of an outlet's tag.
constexpr int outlet_number(std::int32_t tag)
{
  return tag == outlet ? 1 : tag - first_extra_outlet + 2;
}

/// True for cell tags of the fluid domain.
constexpr bool is_fluid_cell(std::int32_t tag)
{
  return tag == fluid || tag == sac;
}

/// True for facet tags that bound the fluid mesh.
constexpr bool is_fluid_facet(std::int32_t tag)
{
  return tag == inlet || is_outlet(tag) || tag == fsi;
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

/// The facet tag of a name: the table's, or outlet_k's ("outlet_1" is
/// `outlet`, k up to max_outlets); nothing for other names.
inline std::optional<std::int32_t> facet_tag(std::string_view name)
{
  if (auto t = lookup(facet_names, name))
    return t;
  constexpr std::string_view prefix = "outlet_";
  if (name.substr(0, prefix.size()) != prefix || name.size() == prefix.size() ||
      name.size() > prefix.size() + 3 || name[prefix.size()] == '0')
    return std::nullopt;
  int k = 0;
  for (char c : name.substr(prefix.size()))
  {
    if (c < '0' || c > '9')
      return std::nullopt;
    k = 10 * k + (c - '0');
  }
  return outlet_tag(k);
}

/// The name of a facet tag: the table's ("outlet" for outlet 1),
/// "outlet_k" for outlet k >= 2, "?" when unknown.
inline std::string facet_name(std::int32_t tag)
{
  if (tag != outlet && is_outlet(tag))
    return "outlet_" + std::to_string(outlet_number(tag));
  return std::string(name_of(facet_names, tag));
}
} // namespace anxfsi::tags
