#pragma once
// The results store of a sweep: DIR/results.sqlite (SQLite). One row per finished point, each
// inserted in its own transaction, so a killed sweep leaves whole rows only. A store is trusted
// only after the checks of every open (docs/SWEEPS.md, "The store"): an SQLite file, PRAGMA
// quick_check, exactly the tables and columns a sweep makes, its format, every id within
// 0..points-1 and a known status; --resume also needs the same build of enmpc and the same
// spec hash. Any SQLite error is an error, never a shorter table.

#include <filesystem>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "sweep_record.hpp"

struct sqlite3;
struct sqlite3_stmt;

namespace enmpc::sim {

// meta.format of the stores this build writes and reads.
inline constexpr const char* kStoreFormat = "enmpc-sweep-2";

class SweepStore {
 public:
  ~SweepStore();
  SweepStore(const SweepStore&) = delete;
  SweepStore& operator=(const SweepStore&) = delete;

  // Creates the store `path` (which must not exist) for `columns`, with the spec's hash and
  // text, the point count and program_version(), and closes it. "" or one line.
  static std::string create(const std::filesystem::path& path, const SweepColumns& columns,
                            const std::string& hash, const std::string& spec_text, long points);
  // Opens an existing store to add the points it lacks: the checks above, then the build of
  // enmpc, the spec hash, the columns and the point count must be this sweep's, and the file
  // writable. nullptr and one line in `error` otherwise; nothing is written before they pass.
  static std::unique_ptr<SweepStore> open_resume(const std::filesystem::path& path,
                                                 const SweepColumns& columns,
                                                 const std::string& hash, long points,
                                                 std::string& error);
  // Opens an existing store to read it (export, pareto), read-only, after the checks above.
  static std::unique_ptr<SweepStore> open_read(const std::filesystem::path& path,
                                               std::string& error);
  // The same checks on the bytes of a store file, read in memory (fuzzing, tests); `name`
  // stands for the path in messages.
  static std::unique_ptr<SweepStore> open_bytes(const std::string& bytes, const std::string& name,
                                                std::string& error);

  // Ids whose rows are final (ascending), and those of points stored as failed because their
  // outputs could not be written (a full disk, a file-size limit): --resume runs those again.
  bool stored_ids(std::vector<long>& final_ids, std::vector<long>& rerun, std::string& error);
  // One transaction: the row is there completely or not at all. A row of a point to rerun
  // replaces the one stored.
  bool insert(const PointRecord& record, std::string& error);
  // Every row ordered by id.
  bool rows(std::vector<std::vector<Cell>>& rows, std::string& error);
  // Switches the journal from WAL to a plain rollback journal, so that the finished store is
  // one file any reader can open, even on read-only media. Best effort (a reader may hold it).
  void finish();

  const std::vector<std::string>& column_names() const { return names_; }
  long points() const { return points_; }
  const std::string& version() const { return version_; }
  // The spec the sweep was made from, as its text (its title names the figures).
  const std::string& spec_text() const { return spec_; }

 private:
  SweepStore() = default;
  std::string check();
  bool step_error(int rc, const std::string& what, std::string& error);
  sqlite3* db_ = nullptr;
  sqlite3_stmt* insert_ = nullptr;
  sqlite3_stmt* replace_ = nullptr;
  std::string name_;  // the path, for messages
  std::vector<std::string> names_;
  long points_ = 0;
  std::string version_;
  std::string spec_;
  std::set<long> rerun_;  // ids whose stored rows a new one replaces
};

// An SQL identifier, double-quoted (column names hold dots).
std::string quote_identifier(const std::string& name);

// The table as RFC 4180 CSV: a header, CRLF line ends, fields with a comma, quote or line
// break quoted with inner quotes doubled; text cells a spreadsheet would run as a formula
// start with ' (table_text.hpp, csv_text); numbers in their shortest exact form.
std::string results_csv(const std::vector<std::string>& names,
                        const std::vector<std::vector<Cell>>& rows);
std::string cell_text(const Cell& cell);
// A cell as a CSV field: a number as is, text through csv_text.
std::string cell_field(const Cell& cell);

// Writes DIR/results.csv from DIR/results.sqlite (the caller holds the folder, sweep_folder.hpp);
// "" or why not. `rows`, if given, gets the number of rows written.
std::string export_results(const std::filesystem::path& dir, long* rows = nullptr);

}  // namespace enmpc::sim
