#include "sweep_store.hpp"

#include <sqlite3.h>

#include <fmt/format.h>

#include "one_line.hpp"
#include "writers.hpp"

namespace enmpc::sim {
namespace {

std::string sql_error(sqlite3* db, const std::string& what) {
  return one_line(fmt::format("{}: {}", what, db ? sqlite3_errmsg(db) : "out of memory"));
}

bool exec(sqlite3* db, const std::string& sql, std::string& error) {
  char* message = nullptr;
  if (sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &message) == SQLITE_OK) return true;
  error = one_line(fmt::format("results store: {}", message ? message : "error"));
  sqlite3_free(message);
  return false;
}

}  // namespace

std::string quote_identifier(const std::string& name) {
  std::string q = "\"";
  for (char c : name) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

SweepStore::~SweepStore() {
  sqlite3_finalize(insert_);
  sqlite3_close(db_);
}

namespace {

// Creates an empty store at `path`: built as path.partial and renamed, so a store that exists
// always has its tables and its spec hash, whenever the process is killed.
std::string create_store(const std::filesystem::path& path, const SweepColumns& columns,
                         const std::string& hash, const std::string& spec_text, long points) {
  const std::string partial = path.string() + ".partial";
  std::error_code ignored;
  for (const char* suffix : {"", "-wal", "-shm", "-journal"})
    std::filesystem::remove(partial + suffix, ignored);
  sqlite3* db = nullptr;
  std::string error;
  if (sqlite3_open_v2(partial.c_str(), &db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) !=
      SQLITE_OK) {
    error = sql_error(db, fmt::format("cannot create {}", partial));
    sqlite3_close(db);
    return error;
  }
  std::string create = "CREATE TABLE points (";
  for (std::size_t i = 0; i < columns.columns.size(); ++i)
    create += (i ? ", " : "") + quote_identifier(columns.columns[i].name) +
              (i == 0 ? " INTEGER PRIMARY KEY" : "");
  create += ");";
  bool ok = exec(db,
                 "PRAGMA journal_mode=WAL; BEGIN; CREATE TABLE meta (key TEXT PRIMARY KEY, value "
                 "TEXT NOT NULL); " +
                     create,
                 error);
  sqlite3_stmt* meta = nullptr;
  if (ok) sqlite3_prepare_v2(db, "INSERT INTO meta VALUES (?, ?)", -1, &meta, nullptr);
  for (const auto& [key, value] : {std::pair<std::string, std::string>{"spec_hash", hash},
                                   {"spec", spec_text},
                                   {"points", std::to_string(points)},
                                   {"format", "enmpc-sweep-1"}}) {
    if (!ok) break;
    sqlite3_bind_text(meta, 1, key.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(meta, 2, value.c_str(), -1, SQLITE_TRANSIENT);
    if (sqlite3_step(meta) != SQLITE_DONE) {
      error = sql_error(db, "results store");
      ok = false;
    }
    sqlite3_reset(meta);
  }
  sqlite3_finalize(meta);
  ok = ok && exec(db, "COMMIT;", error);
  // Closing checkpoints the log into the file and removes it: one file to rename.
  if (sqlite3_close(db) != SQLITE_OK && ok) {
    error = fmt::format("cannot close {}", partial);
    ok = false;
  }
  if (!ok) return error;
  std::filesystem::rename(partial, path, ignored);
  if (ignored)
    return fmt::format("cannot rename {} to {}: {}", partial, path.string(), ignored.message());
  return {};
}

}  // namespace

std::unique_ptr<SweepStore> SweepStore::open(const std::filesystem::path& path,
                                             const SweepColumns& columns, const std::string& hash,
                                             const std::string& spec_text, long points, bool resume,
                                             std::string& error) {
  const bool existed = std::filesystem::exists(path);
  if (existed && !resume) {
    error = fmt::format("{} exists: pass --resume to finish that sweep, or choose another --out",
                        path.string());
    return nullptr;
  }
  if (!existed) {
    error = create_store(path, columns, hash, spec_text, points);
    if (!error.empty()) return nullptr;
  }
  std::unique_ptr<SweepStore> store(new SweepStore);
  if (sqlite3_open_v2(path.c_str(), &store->db_, SQLITE_OPEN_READWRITE, nullptr) != SQLITE_OK) {
    error = sql_error(store->db_, fmt::format("cannot open {}", path.string()));
    return nullptr;
  }
  sqlite3* db = store->db_;
  sqlite3_busy_timeout(db, 10000);
  // WAL: a commit is one append to the log; NORMAL sync survives the process being killed
  // (a power cut may lose the last commits, never a row's half).
  if (!exec(db, "PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL;", error)) return nullptr;
  for (const SweepColumn& c : columns.columns) store->names_.push_back(c.name);
  const std::string stored = store->meta("spec_hash");
  if (stored.empty()) {
    error = fmt::format("{} is not a sweep's results store", path.string());
    return nullptr;
  }
  if (stored != hash) {
    error = fmt::format(
        "{} was made by a different spec (hash {}, this spec {}): resume it with its own spec "
        "or choose another --out",
        path.string(), stored, hash);
    return nullptr;
  }
  std::string insert = "INSERT INTO points VALUES (";
  for (std::size_t i = 0; i < columns.columns.size(); ++i) insert += i ? ", ?" : "?";
  insert += ")";
  if (sqlite3_prepare_v2(db, insert.c_str(), -1, &store->insert_, nullptr) != SQLITE_OK) {
    error = sql_error(db, "results store");
    return nullptr;
  }
  return store;
}

std::unique_ptr<SweepStore> SweepStore::open_read(const std::filesystem::path& path,
                                                  std::string& error) {
  if (!std::filesystem::exists(path)) {
    error = fmt::format("{}: no such results store (run enmpc sweep first)", path.string());
    return nullptr;
  }
  std::unique_ptr<SweepStore> store(new SweepStore);
  if (sqlite3_open_v2(path.c_str(), &store->db_, SQLITE_OPEN_READWRITE, nullptr) != SQLITE_OK) {
    error = sql_error(store->db_, fmt::format("cannot open {}", path.string()));
    return nullptr;
  }
  sqlite3_busy_timeout(store->db_, 10000);
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v2(store->db_, "SELECT * FROM points LIMIT 0", -1, &s, nullptr) !=
      SQLITE_OK) {
    error = fmt::format("{} is not a sweep's results store", path.string());
    sqlite3_finalize(s);
    return nullptr;
  }
  for (int i = 0; i < sqlite3_column_count(s); ++i)
    store->names_.push_back(sqlite3_column_name(s, i));
  sqlite3_finalize(s);
  return store;
}

std::string SweepStore::meta(const std::string& key) {
  sqlite3_stmt* s = nullptr;
  std::string value;
  if (sqlite3_prepare_v2(db_, "SELECT value FROM meta WHERE key = ?", -1, &s, nullptr) ==
      SQLITE_OK) {
    sqlite3_bind_text(s, 1, key.c_str(), -1, SQLITE_TRANSIENT);
    if (sqlite3_step(s) == SQLITE_ROW)
      value = reinterpret_cast<const char*>(sqlite3_column_text(s, 0));
  }
  sqlite3_finalize(s);
  return value;
}

std::vector<long> SweepStore::stored_ids() {
  std::vector<long> ids;
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(db_, "SELECT id FROM points ORDER BY id", -1, &s, nullptr);
  while (sqlite3_step(s) == SQLITE_ROW)
    ids.push_back(static_cast<long>(sqlite3_column_int64(s, 0)));
  sqlite3_finalize(s);
  return ids;
}

bool SweepStore::insert(const PointRecord& record, std::string& error) {
  if (record.cells.size() != names_.size()) {
    error = "results store: a row does not match the table's columns";
    return false;
  }
  for (std::size_t i = 0; i < record.cells.size(); ++i) {
    const int at = static_cast<int>(i) + 1;
    const Cell& c = record.cells[i];
    if (const auto* n = std::get_if<std::int64_t>(&c)) {
      sqlite3_bind_int64(insert_, at, *n);
    } else if (const auto* d = std::get_if<double>(&c)) {
      sqlite3_bind_double(insert_, at, *d);
    } else if (const auto* t = std::get_if<std::string>(&c)) {
      sqlite3_bind_text(insert_, at, t->c_str(), static_cast<int>(t->size()), SQLITE_TRANSIENT);
    } else {
      sqlite3_bind_null(insert_, at);
    }
  }
  // Outside BEGIN ... COMMIT a single INSERT is its own transaction (autocommit).
  const int rc = sqlite3_step(insert_);
  sqlite3_reset(insert_);
  sqlite3_clear_bindings(insert_);
  if (rc != SQLITE_DONE) {
    error = sql_error(db_, fmt::format("results store: point {}", record.id));
    return false;
  }
  return true;
}

std::vector<std::vector<Cell>> SweepStore::rows() {
  std::vector<std::vector<Cell>> rows;
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(db_, "SELECT * FROM points ORDER BY id", -1, &s, nullptr);
  while (sqlite3_step(s) == SQLITE_ROW) {
    std::vector<Cell> row;
    for (int i = 0; i < sqlite3_column_count(s); ++i) {
      switch (sqlite3_column_type(s, i)) {
        case SQLITE_INTEGER:
          row.emplace_back(static_cast<std::int64_t>(sqlite3_column_int64(s, i)));
          break;
        case SQLITE_FLOAT:
          row.emplace_back(sqlite3_column_double(s, i));
          break;
        case SQLITE_TEXT:
          row.emplace_back(std::string(reinterpret_cast<const char*>(sqlite3_column_text(s, i)),
                                       static_cast<std::size_t>(sqlite3_column_bytes(s, i))));
          break;
        default:
          row.emplace_back(std::monostate{});
      }
    }
    rows.push_back(std::move(row));
  }
  sqlite3_finalize(s);
  return rows;
}

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string q = "\"";
  for (char c : text) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string cell_text(const Cell& cell) {
  if (const auto* n = std::get_if<std::int64_t>(&cell)) return std::to_string(*n);
  if (const auto* d = std::get_if<double>(&cell)) return fmt::format("{}", *d);
  if (const auto* t = std::get_if<std::string>(&cell)) return *t;
  return {};
}

std::string results_csv(const std::vector<std::string>& names,
                        const std::vector<std::vector<Cell>>& rows) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i) out += ',';
    out += csv_field(names[i]);
  }
  out += "\r\n";
  for (const std::vector<Cell>& row : rows) {
    for (std::size_t i = 0; i < row.size(); ++i) {
      if (i) out += ',';
      out += csv_field(cell_text(row[i]));
    }
    out += "\r\n";
  }
  return out;
}

std::string export_results(const std::filesystem::path& dir) {
  std::string error;
  std::unique_ptr<SweepStore> store = SweepStore::open_read(dir / "results.sqlite", error);
  if (!store) return error;
  return write_file_atomically(dir / "results.csv",
                               results_csv(store->column_names(), store->rows()));
}

}  // namespace enmpc::sim
