#pragma once
// The results store of a sweep: DIR/results.sqlite (SQLite, WAL). One row per finished point,
// each inserted in its own transaction, so a killed sweep leaves whole rows only; the spec's
// hash in the `meta` table lets --resume refuse a different spec.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "sweep_record.hpp"

struct sqlite3;
struct sqlite3_stmt;

namespace enmpc::sim {

class SweepStore {
 public:
  ~SweepStore();
  SweepStore(const SweepStore&) = delete;
  SweepStore& operator=(const SweepStore&) = delete;

  // Creates `path` (which must not exist) for `columns`, or with `resume` opens an existing
  // one made by the spec with hash `hash` (creating it if absent). nullptr and one line in
  // `error` on failure.
  static std::unique_ptr<SweepStore> open(const std::filesystem::path& path,
                                          const SweepColumns& columns, const std::string& hash,
                                          const std::string& spec_text, long points, bool resume,
                                          std::string& error);
  // Opens an existing store to read it (export, pareto).
  static std::unique_ptr<SweepStore> open_read(const std::filesystem::path& path,
                                               std::string& error);

  // Ids already stored, ascending.
  std::vector<long> stored_ids();
  // One transaction: the row is there completely or not at all.
  bool insert(const PointRecord& record, std::string& error);

  const std::vector<std::string>& column_names() const { return names_; }
  std::string meta(const std::string& key);
  // Every row ordered by id.
  std::vector<std::vector<Cell>> rows();

 private:
  SweepStore() = default;
  sqlite3* db_ = nullptr;
  sqlite3_stmt* insert_ = nullptr;
  std::vector<std::string> names_;
};

// An SQL identifier, double-quoted (column names hold dots).
std::string quote_identifier(const std::string& name);

// The table as RFC 4180 CSV: a header, CRLF line ends, fields with a comma, quote or line
// break quoted with inner quotes doubled; numbers in their shortest exact form.
std::string results_csv(const std::vector<std::string>& names,
                        const std::vector<std::vector<Cell>>& rows);
std::string csv_field(const std::string& text);
std::string cell_text(const Cell& cell);

// Writes DIR/results.csv from DIR/results.sqlite; "" or why not.
std::string export_results(const std::filesystem::path& dir);

}  // namespace enmpc::sim
