#include "points_io.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "vantage/errors.hpp"
#include "vantage/geometry/format.hpp"
#include "vantage/limits.hpp"

namespace vantage::geometry::detail {
namespace {

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

std::vector<std::string> SplitCommas(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, ',');) out.push_back(Trim(cell));
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

// A whole cell as a finite number, else false.
bool ParseNumber(const std::string& cell, double* out) {
  if (cell.empty()) return false;
  char* end = nullptr;
  *out = std::strtod(cell.c_str(), &end);
  return end == cell.c_str() + cell.size() && std::isfinite(*out);
}

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

void CheckCount(const std::string& path, int line, const std::string& field,
                size_t count) {
  if (count > BudgetCount(kRoiPointBytes))
    throw InputError(
        path, line, field,
        "too many points for the memory budget (got " + std::to_string(count) + ")");
}

PointList LoadCsv(const std::string& path, const std::string& field) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, field, "cannot open the points file");
  // Column of x, y, z and weights (-1: none) once the first data line is known.
  int col[4] = {0, 1, 2, -1};
  size_t width = 0;
  PointList out;
  std::string text;
  for (int line = 1; std::getline(in, text); ++line) {
    const std::string t = Trim(text);
    if (t.empty() || t[0] == '#') continue;
    const std::vector<std::string> cells = SplitCommas(t);
    double v = 0.0;
    if (width == 0 && !ParseNumber(cells[0], &v)) {  // the header
      const char* names[4] = {"x", "y", "z", "weights"};
      for (int k = 0; k < 4; ++k) {
        const auto it = std::find_if(cells.begin(), cells.end(),
                                     [&](const auto& c) { return Lower(c) == names[k]; });
        if (it == cells.end() && k < 3)
          throw InputError(path, line, field,
                           std::string("the header has no column \"") + names[k] +
                               "\" (got \"" + t + "\", expected x,y,z[,weights])");
        col[k] = it == cells.end() ? -1 : static_cast<int>(it - cells.begin());
      }
      width = cells.size();
      continue;
    }
    if (width == 0) {  // no header: x,y,z or x,y,z,weights
      width = cells.size();
      if (width != 3 && width != 4)
        throw InputError(path, line, field,
                         "expected 3 columns x,y,z or 4 x,y,z,weights (got " +
                             std::to_string(width) + " columns)");
      if (width == 4) col[3] = 3;
    }
    if (cells.size() != width)
      throw InputError(path, line, field,
                       "expected " + std::to_string(width) + " columns (got " +
                           std::to_string(cells.size()) + ": \"" + t + "\")");
    Eigen::Vector3d p;
    for (int k = 0; k < 4; ++k) {
      if (col[k] < 0) continue;
      const std::string& cell = cells[static_cast<size_t>(col[k])];
      if (!ParseNumber(cell, &v))
        throw InputError(path, line, field,
                         std::string("column ") + std::to_string(col[k] + 1) +
                             ": expected a finite number (got \"" + cell + "\")");
      if (k < 3 && std::abs(v) > kMaxCoordinateM)
        throw InputError(
            path, line, field,
            "coordinate beyond +-" + Num(kMaxCoordinateM) + " m (got " + Num(v) + ")");
      if (k < 3) p[k] = v;
      if (k == 3) out.weights.push_back(v);
    }
    out.points.push_back(p);
    CheckCount(path, line, field, out.points.size());
  }
  if (in.bad()) throw InputError(path, 0, field, "cannot read the points file");
  return out;
}

size_t PlyTypeSize(const std::string& type) {
  if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") return 1;
  if (type == "short" || type == "ushort" || type == "int16" || type == "uint16")
    return 2;
  if (type == "int" || type == "uint" || type == "int32" || type == "uint32" ||
      type == "float" || type == "float32")
    return 4;
  if (type == "double" || type == "float64") return 8;
  return 0;
}

PointList LoadPly(const std::string& path, const std::string& field) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, field, "cannot open the points file");
  const auto fail = [&](int line, const std::string& problem) {
    throw InputError(path, line, field, problem);
  };
  std::string text;
  int line = 1;
  if (!std::getline(in, text) || Trim(text) != "ply")
    fail(1, "not a PLY file: the first line must be \"ply\"");
  bool binary = false, in_vertex = false, seen_vertex = false;
  size_t count = 0, stride = 0;
  int xyz_offset[3] = {-1, -1, -1};
  bool xyz_double[3] = {false, false, false};
  int xyz_column[3] = {-1, -1, -1};
  int columns = 0;
  for (++line; std::getline(in, text); ++line) {
    std::istringstream ss(Trim(text));
    std::string word;
    ss >> word;
    if (word == "end_header") break;
    if (word == "comment" || word == "obj_info" || word.empty()) continue;
    if (word == "format") {
      std::string kind;
      ss >> kind;
      if (kind == "binary_little_endian")
        binary = true;
      else if (kind != "ascii")
        fail(line, "unsupported PLY format (got \"" + kind +
                       "\", expected ascii or binary_little_endian)");
    } else if (word == "element") {
      std::string name;
      long long n = -1;
      ss >> name >> n;
      if (seen_vertex && name != "vertex") {
        in_vertex = false;  // later elements (faces) are not read
        continue;
      }
      if (name != "vertex")
        fail(line, "the vertex element must come first (got element \"" + name + "\")");
      if (n < 0) fail(line, "bad vertex count (got \"" + Trim(text) + "\")");
      count = static_cast<size_t>(n);
      CheckCount(path, line, field, count);
      in_vertex = seen_vertex = true;
    } else if (word == "property") {
      if (!in_vertex) continue;
      std::string type, name;
      ss >> type >> name;
      if (type == "list") fail(line, "a vertex element with a list property");
      const size_t size = PlyTypeSize(type);
      if (size == 0) fail(line, "unknown PLY property type (got \"" + type + "\")");
      for (int k = 0; k < 3; ++k)
        if (name == std::string(1, "xyz"[k])) {
          if (type != "float" && type != "float32" && type != "double" &&
              type != "float64")
            fail(line, "vertex " + name + " must be float or double (got " + type + ")");
          xyz_offset[k] = static_cast<int>(stride);
          xyz_double[k] = size == 8;
          xyz_column[k] = columns;
        }
      stride += size;
      ++columns;
    } else {
      fail(line, "unexpected PLY header line (got \"" + Trim(text) + "\")");
    }
  }
  if (!in) fail(line, "the PLY header has no end_header line");
  if (!seen_vertex) fail(line, "the PLY file has no vertex element");
  for (int k = 0; k < 3; ++k)
    if (xyz_offset[k] < 0)
      fail(line, std::string("the vertex element has no ") + "xyz"[k] + " property");
  PointList out;
  out.points.reserve(count);
  std::vector<char> record(stride);
  for (size_t i = 0; i < count; ++i) {
    Eigen::Vector3d p;
    if (binary) {
      if (!in.read(record.data(), static_cast<std::streamsize>(stride)))
        fail(0, "the file ends after " + std::to_string(i) + " of " +
                    std::to_string(count) + " vertices");
      for (int k = 0; k < 3; ++k) {
        if (xyz_double[k]) {
          double d;
          std::memcpy(&d, record.data() + xyz_offset[k], 8);
          p[k] = d;
        } else {
          float f;
          std::memcpy(&f, record.data() + xyz_offset[k], 4);
          p[k] = f;
        }
      }
    } else {
      ++line;
      if (!std::getline(in, text))
        fail(line, "the file ends after " + std::to_string(i) + " of " +
                       std::to_string(count) + " vertices");
      std::istringstream ss(text);
      std::vector<std::string> cells;
      for (std::string c; ss >> c;) cells.push_back(c);
      if (cells.size() < static_cast<size_t>(columns))
        fail(line, "expected " + std::to_string(columns) + " values (got " +
                       std::to_string(cells.size()) + ")");
      for (int k = 0; k < 3; ++k)
        if (!ParseNumber(cells[static_cast<size_t>(xyz_column[k])], &p[k]))
          fail(line, std::string("vertex ") + "xyz"[k] +
                         ": expected a finite number (got \"" +
                         cells[static_cast<size_t>(xyz_column[k])] + "\")");
    }
    if (!p.allFinite() || p.cwiseAbs().maxCoeff() > kMaxCoordinateM)
      fail(binary ? 0 : line, "vertex " + std::to_string(i) +
                                  ": coordinate not finite or beyond +-" +
                                  Num(kMaxCoordinateM) + " m");
    out.points.push_back(p);
  }
  return out;
}

}  // namespace

PointList LoadPointList(const std::string& path, const std::string& field) {
  const std::string ext = Lower(std::filesystem::path(path).extension().string());
  if (ext == ".csv") return LoadCsv(path, field);
  if (ext == ".ply") return LoadPly(path, field);
  throw InputError(path, 0, field,
                   "expected a .csv or .ply points file (got \"" + ext + "\")");
}

}  // namespace vantage::geometry::detail
