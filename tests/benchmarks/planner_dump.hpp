#pragma once
// Reads a planner dump (VANTAGE_RG_DUMP=PREFIX writes one per row-generation
// round, planning/src/scale_planner.cpp): little endian u32 num_rows,
// u64 num_cols, u64 nnz, u64 col_start[num_cols + 1], u32 col_rows[nnz],
// i32 demand[num_rows]. Throws std::runtime_error naming the file when it
// cannot be opened, is truncated or is not a valid SparseCover.
#include <fstream>
#include <stdexcept>
#include <string>

#include "vantage/planning/sparse_cover.hpp"

namespace vantage::planning::bench {

template <typename T>
void ReadDumpArray(std::ifstream& in, T* data, size_t count, const std::string& path) {
  in.read(reinterpret_cast<char*>(data), static_cast<std::streamsize>(count * sizeof(T)));
  if (!in) throw std::runtime_error(path + ": truncated");
}

inline SparseCover LoadPlannerDump(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open");
  SparseCover p;
  uint64_t cols = 0, nnz = 0;
  ReadDumpArray(in, &p.num_rows, 1, path);
  ReadDumpArray(in, &cols, 1, path);
  ReadDumpArray(in, &nnz, 1, path);
  p.col_start.resize(cols + 1);
  p.col_rows.resize(nnz);
  p.demand.resize(p.num_rows);
  ReadDumpArray(in, p.col_start.data(), cols + 1, path);
  ReadDumpArray(in, p.col_rows.data(), nnz, path);
  ReadDumpArray(in, p.demand.data(), p.num_rows, path);
  if (const std::string e = p.validate(); !e.empty())
    throw std::runtime_error(path + ": " + e);
  return p;
}

}  // namespace vantage::planning::bench
