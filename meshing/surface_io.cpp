// STL and VTP readers for segmented vessel surfaces.
#include "meshing/surface_io.h"
#include <algorithm>
#include <cstring>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <zlib.h>

namespace anxfsi::meshing
{
namespace fs = std::filesystem;
namespace
{
/// The whole file, inflated if it is gzip-compressed (zlib reads plain
/// files unchanged).
std::string file_bytes(const fs::path& file)
{
  if (!fs::exists(file))
    throw std::runtime_error(file.string() + ": no such surface file");
  gzFile in = gzopen(file.c_str(), "rb");
  if (!in)
    throw std::runtime_error(file.string() + ": cannot open it");
  std::string bytes;
  char buffer[1 << 16];
  int n;
  while ((n = gzread(in, buffer, sizeof buffer)) > 0)
    bytes.append(buffer, n);
  const bool failed = n < 0;
  gzclose(in);
  if (failed)
    throw std::runtime_error(file.string() + ": corrupt gzip data");
  return bytes;
}

/// Add one polygon (corner node indices) as a fan of triangles.
void add_polygon(SurfaceFile& s, const std::vector<std::int64_t>& corners,
                 std::int32_t solid, const std::string& where)
{
  if (corners.size() < 3)
    throw std::runtime_error(where + ": a face with fewer than 3 corners");
  if (corners.size() > 3)
    ++s.polygons_split;
  for (std::size_t k = 1; k + 1 < corners.size(); ++k)
  {
    s.triangles.insert(s.triangles.end(),
                       {corners[0], corners[k], corners[k + 1]});
    s.solid.push_back(solid);
  }
}

SurfaceFile read_binary_stl(const std::string& bytes, std::uint32_t count)
{
  SurfaceFile s;
  s.solid_names = {""};
  for (std::size_t f = 0; f < count; ++f)
  {
    const char* p = bytes.data() + 84 + 50 * f + 12; // skip the normal
    for (int k = 0; k < 9; ++k)
    {
      float value;
      std::memcpy(&value, p + 4 * k, 4);
      s.x.push_back(value);
    }
    const auto first = static_cast<std::int64_t>(3 * f);
    add_polygon(s, {first, first + 1, first + 2}, 0, "");
  }
  return s;
}

SurfaceFile read_ascii_stl(const std::string& bytes, const std::string& where)
{
  SurfaceFile s;
  std::istringstream text(bytes);
  std::string word;
  std::vector<std::int64_t> loop;
  std::int32_t solid = -1;
  while (text >> word)
  {
    if (word == "solid")
    {
      std::string name;
      std::getline(text, name);
      name.erase(0, name.find_first_not_of(" \t"));
      name.erase(name.find_last_not_of(" \t\r") + 1);
      s.solid_names.push_back(name);
      solid = static_cast<std::int32_t>(s.solid_names.size()) - 1;
    }
    else if (word == "vertex")
    {
      double v[3];
      if (!(text >> v[0] >> v[1] >> v[2]))
        throw std::runtime_error(where + ": malformed STL vertex");
      loop.push_back(static_cast<std::int64_t>(s.x.size() / 3));
      s.x.insert(s.x.end(), v, v + 3);
    }
    else if (word == "endloop")
    {
      add_polygon(s, loop, std::max(solid, 0), where);
      loop.clear();
    }
  }
  if (s.solid_names.empty())
    s.solid_names = {""};
  return s;
}

SurfaceFile read_stl_bytes(const std::string& bytes, const std::string& where)
{
  std::uint32_t count = 0;
  if (bytes.size() >= 84)
    std::memcpy(&count, bytes.data() + 80, 4);
  if (bytes.size() >= 84 && bytes.size() == 84 + 50 * std::size_t(count))
    return read_binary_stl(bytes, count);
  return read_ascii_stl(bytes, where);
}

// ---- VTP ---------------------------------------------------------------

/// The value of attribute `name` in an XML start tag, "" if absent.
std::string attribute(const std::string& tag, const std::string& name)
{
  std::smatch m;
  if (std::regex_search(tag, m, std::regex("\\b" + name + "=\"([^\"]*)\"")))
    return m[1];
  return "";
}

/// Base64 decoding, in blocks of four characters (VTK writes the header
/// and the data as separately padded blocks).
std::string base64_decode(const std::string& text, const std::string& where)
{
  auto value = [](char c) -> int
  {
    if (c >= 'A' && c <= 'Z')
      return c - 'A';
    if (c >= 'a' && c <= 'z')
      return c - 'a' + 26;
    if (c >= '0' && c <= '9')
      return c - '0' + 52;
    return c == '+' ? 62 : c == '/' ? 63 : -1;
  };
  std::string chars;
  for (char c : text)
    if (!std::isspace(static_cast<unsigned char>(c)))
      chars.push_back(c);
  if (chars.size() % 4 != 0)
    throw std::runtime_error(where + ": malformed base64 data");
  std::string out;
  for (std::size_t i = 0; i < chars.size(); i += 4)
  {
    int v[4], pad = 0;
    for (int k = 0; k < 4; ++k)
    {
      v[k] = chars[i + k] == '=' ? (++pad, 0) : value(chars[i + k]);
      if (v[k] < 0)
        throw std::runtime_error(where + ": malformed base64 data");
    }
    const std::uint32_t n = (v[0] << 18) | (v[1] << 12) | (v[2] << 6) | v[3];
    out.push_back(static_cast<char>(n >> 16));
    if (pad < 2)
      out.push_back(static_cast<char>((n >> 8) & 0xff));
    if (pad < 1)
      out.push_back(static_cast<char>(n & 0xff));
  }
  return out;
}

/// The numbers of a DataArray (start tag `tag`, body `body`).
std::vector<double> data_array(const std::string& tag, const std::string& body,
                               const std::string& header_type,
                               const std::string& where)
{
  const std::string type = attribute(tag, "type");
  const std::string format = attribute(tag, "format");
  std::vector<double> values;
  if (format == "ascii")
  {
    std::istringstream in(body);
    double v;
    while (in >> v)
      values.push_back(v);
    return values;
  }
  if (format != "binary")
    throw std::runtime_error(where + ": DataArray format \"" + format +
                             "\" is not supported (ascii or binary)");
  const std::string bytes = base64_decode(body, where);
  const std::size_t header = header_type == "UInt64" ? 8 : 4;
  const std::map<std::string, int> sizes{{"Float32", 4}, {"Float64", 8},
                                         {"Int32", 4},   {"Int64", 8},
                                         {"UInt32", 4},  {"UInt64", 8}};
  auto size = sizes.find(type);
  if (size == sizes.end() || bytes.size() < header)
    throw std::runtime_error(where + ": DataArray type \"" + type +
                             "\" is not supported");
  const int w = size->second;
  for (std::size_t p = header; p + w <= bytes.size(); p += w)
  {
    const char* b = bytes.data() + p;
    auto read = [&](auto v)
    {
      std::memcpy(&v, b, sizeof v);
      return static_cast<double>(v);
    };
    if (type == "Float32")
      values.push_back(read(float{}));
    else if (type == "Float64")
      values.push_back(read(double{}));
    else if (type == "Int32")
      values.push_back(read(std::int32_t{}));
    else if (type == "UInt32")
      values.push_back(read(std::uint32_t{}));
    else if (type == "Int64")
      values.push_back(read(std::int64_t{}));
    else
      values.push_back(read(std::uint64_t{}));
  }
  return values;
}

/// The DataArrays inside section `section` (e.g. "Points", "Polys") of a
/// piece, by their Name attribute (the first unnamed one as "").
std::map<std::string, std::vector<double>>
section_arrays(const std::string& piece, const std::string& section,
               const std::string& header_type, const std::string& where)
{
  std::map<std::string, std::vector<double>> arrays;
  const auto open = piece.find("<" + section + ">");
  const auto close = piece.find("</" + section + ">");
  if (open == std::string::npos || close == std::string::npos)
    return arrays;
  const std::string body = piece.substr(open, close - open);
  static const std::regex array_re("<DataArray([^>]*)>([^<]*)</DataArray>");
  for (auto it = std::sregex_iterator(body.begin(), body.end(), array_re);
       it != std::sregex_iterator(); ++it)
    arrays.emplace(attribute((*it)[1], "Name"),
                   data_array((*it)[1], (*it)[2], header_type, where));
  return arrays;
}

SurfaceFile read_vtp_bytes(const std::string& bytes, const std::string& where)
{
  const auto vtk = bytes.find("<VTKFile");
  if (vtk == std::string::npos || bytes.find("PolyData") == std::string::npos)
    throw std::runtime_error(where + ": not a VTK PolyData XML file");
  const std::string root = bytes.substr(vtk, bytes.find('>', vtk) - vtk);
  if (!attribute(root, "compressor").empty())
    throw std::runtime_error(where +
                             ": compressed VTP data is not supported "
                             "(write it uncompressed, ascii or binary)");
  if (bytes.find("<AppendedData") != std::string::npos)
    throw std::runtime_error(where + ": appended VTP data is not supported "
                                     "(write it inline, ascii or binary)");
  const std::string header_type = attribute(root, "header_type");
  SurfaceFile s;
  static const std::regex piece_re("<Piece([^>]*)>([\\s\\S]*?)</Piece>");
  for (auto it = std::sregex_iterator(bytes.begin(), bytes.end(), piece_re);
       it != std::sregex_iterator(); ++it)
  {
    const std::string piece = (*it)[2];
    const std::string strips = attribute((*it)[1], "NumberOfStrips");
    if (!strips.empty() && strips != "0")
      throw std::runtime_error(where + ": triangle strips are not supported");
    auto points = section_arrays(piece, "Points", header_type, where);
    auto polys = section_arrays(piece, "Polys", header_type, where);
    if (points.empty() || !polys.count("connectivity") ||
        !polys.count("offsets"))
      throw std::runtime_error(where + ": a Piece without Points or Polys");
    const auto first = static_cast<std::int64_t>(s.x.size() / 3);
    const std::vector<double>& p = points.begin()->second;
    s.x.insert(s.x.end(), p.begin(), p.end());
    const auto& conn = polys["connectivity"];
    std::size_t begin = 0;
    const auto piece_index = static_cast<std::int32_t>(s.solid_names.size());
    s.solid_names.push_back("");
    for (double end : polys["offsets"])
    {
      std::vector<std::int64_t> corners;
      for (auto k = begin; k < static_cast<std::size_t>(end); ++k)
      {
        const auto v = static_cast<std::int64_t>(conn.at(k));
        if (v < 0 || first + v >= static_cast<std::int64_t>(s.x.size() / 3))
          throw std::runtime_error(where + ": a polygon uses point " +
                                   std::to_string(v) + ", out of range");
        corners.push_back(first + v);
      }
      add_polygon(s, corners, piece_index, where);
      begin = static_cast<std::size_t>(end);
    }
  }
  return s;
}
} // namespace

std::string surface_format(const fs::path& file)
{
  fs::path p = file;
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  if (ext == ".gz")
  {
    p = p.stem();
    ext = p.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  }
  return ext;
}

SurfaceFile read_surface_file(const fs::path& file)
{
  const std::string format = surface_format(file);
  if (format != ".stl" && format != ".vtp")
    throw std::runtime_error(file.string() +
                             ": unknown surface format (expected .stl or "
                             ".vtp, optionally .gz)");
  const std::string bytes = file_bytes(file);
  SurfaceFile s = format == ".stl" ? read_stl_bytes(bytes, file.string())
                                   : read_vtp_bytes(bytes, file.string());
  if (s.triangles.empty())
    throw std::runtime_error(file.string() + ": the surface has no faces");
  return s;
}
} // namespace anxfsi::meshing
