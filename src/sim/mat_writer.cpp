#include "mat_writer.hpp"

#include <matio.h>

#include <system_error>

#include <fmt/format.h>

namespace enmpc::sim {

namespace {

matvar_t* doubles(const char* name, std::size_t rows, std::size_t cols, const double* data) {
  std::size_t dims[2] = {rows, cols};
  return Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, const_cast<double*>(data), 0);
}

// A list of lists of numbers, all of one length: a matrix (MATLAB stores columns first).
bool is_matrix(const nlohmann::json& j, std::size_t& cols) {
  if (!j.is_array() || j.empty() || !j[0].is_array()) return false;
  cols = j[0].size();
  for (const auto& row : j) {
    if (!row.is_array() || row.size() != cols) return false;
    for (const auto& x : row)
      if (!x.is_number()) return false;
  }
  return true;
}

matvar_t* to_matvar(const char* name, const nlohmann::json& j) {
  if (j.is_number()) {
    const double x = j.get<double>();
    return doubles(name, 1, 1, &x);
  }
  if (j.is_boolean()) {
    unsigned char x = j.get<bool>() ? 1 : 0;
    std::size_t dims[2] = {1, 1};
    return Mat_VarCreate(name, MAT_C_UINT8, MAT_T_UINT8, 2, dims, &x, MAT_F_LOGICAL);
  }
  if (j.is_string()) {
    const std::string s = j.get<std::string>();
    std::size_t dims[2] = {s.empty() ? 0u : 1u, s.size()};
    return Mat_VarCreate(name, MAT_C_CHAR, MAT_T_UTF8, 2, dims, const_cast<char*>(s.data()), 0);
  }
  if (j.is_object()) {
    std::vector<std::string> keys;
    for (auto it = j.begin(); it != j.end(); ++it) keys.push_back(it.key());
    std::vector<const char*> fields;
    for (const std::string& k : keys) fields.push_back(k.c_str());
    std::size_t dims[2] = {1, 1};
    matvar_t* s =
        Mat_VarCreateStruct(name, 2, dims, fields.data(), static_cast<unsigned>(fields.size()));
    for (const std::string& k : keys)
      Mat_VarSetStructFieldByName(s, k.c_str(), 0, to_matvar(nullptr, j[k]));
    return s;
  }
  if (j.is_array()) {
    std::size_t cols = 0;
    bool numbers = true;
    for (const auto& x : j) numbers = numbers && x.is_number();
    if (numbers) {
      std::vector<double> v;
      for (const auto& x : j) v.push_back(x.get<double>());
      return doubles(name, v.empty() ? 0 : 1, v.size(), v.data());
    }
    if (is_matrix(j, cols)) {
      const std::size_t rows = j.size();
      std::vector<double> v(rows * cols);
      for (std::size_t r = 0; r < rows; ++r)
        for (std::size_t c = 0; c < cols; ++c) v[c * rows + r] = j[r][c].get<double>();
      return doubles(name, rows, cols, v.data());
    }
    std::size_t dims[2] = {1, j.size()};
    matvar_t* cell = Mat_VarCreate(name, MAT_C_CELL, MAT_T_CELL, 2, dims, nullptr, 0);
    for (std::size_t i = 0; i < j.size(); ++i)
      Mat_VarSetCell(cell, static_cast<int>(i), to_matvar(nullptr, j[i]));
    return cell;
  }
  return doubles(name, 0, 0, nullptr);  // null: []
}

}  // namespace

std::string write_mat(const std::filesystem::path& path, const ColumnTraceSink& trace,
                      const nlohmann::json& summary) {
  std::filesystem::path temporary = path;
  temporary += ".partial";
  mat_t* mat = Mat_CreateVer(temporary.c_str(), nullptr, MAT_FT_MAT5);
  if (mat == nullptr) return fmt::format("cannot write {}", temporary.string());

  std::size_t dims[2] = {1, 1};
  std::vector<const char*> fields = trace.names();
  matvar_t* trace_var =
      Mat_VarCreateStruct("trace", 2, dims, fields.data(), static_cast<unsigned>(fields.size()));
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const std::vector<double>& c = trace.column(i);
    Mat_VarSetStructFieldByName(trace_var, fields[i], 0, doubles(nullptr, c.size(), 1, c.data()));
  }
  matvar_t* summary_var = to_matvar("summary", summary);
  const bool written = Mat_VarWrite(mat, trace_var, MAT_COMPRESSION_NONE) == 0 &&
                       Mat_VarWrite(mat, summary_var, MAT_COMPRESSION_NONE) == 0;
  Mat_VarFree(trace_var);
  Mat_VarFree(summary_var);
  const bool closed = Mat_Close(mat) == 0;
  std::error_code error;
  if (!written || !closed) {
    std::filesystem::remove(temporary, error);
    return fmt::format("cannot write {}", temporary.string());
  }
  std::filesystem::rename(temporary, path, error);
  if (error)
    return fmt::format("cannot rename {} to {}: {}", temporary.string(), path.string(),
                       error.message());
  return {};
}

}  // namespace enmpc::sim
