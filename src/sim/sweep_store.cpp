#include "sweep_store.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <sqlite3.h>

#include <algorithm>
#include <charconv>
#include <cstring>
#include <functional>
#include <map>
#include <set>

#include <fmt/format.h>

#include "one_line.hpp"
#include "program_version.hpp"
#include "result_folder.hpp"
#include "table_text.hpp"
#include "writers.hpp"

namespace enmpc::sim {
namespace {

namespace fs = std::filesystem;

// The first 16 bytes of every SQLite database file.
constexpr char kSqliteHeader[16] = "SQLite format 3";

std::string sqlite_message(sqlite3* db) {
  return db ? sqlite3_errmsg(db) : "out of memory";
}

bool exec(sqlite3* db, const std::string& sql, const std::string& name, std::string& error) {
  char* message = nullptr;
  if (sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &message) == SQLITE_OK) return true;
  error = one_line(fmt::format("{}: {}", name, message ? message : sqlite_message(db)));
  sqlite3_free(message);
  return false;
}

// Runs `sql` (with `bind` binding its parameters), handing each row to `row`; false and the
// SQLite message on any error, so that a damaged page is an error and not the end of a table.
bool each_row(sqlite3* db, const std::string& sql, const std::function<void(sqlite3_stmt*)>& row,
              std::string& error, const std::function<void(sqlite3_stmt*)>& bind = {}) {
  sqlite3_stmt* s = nullptr;
  int rc = sqlite3_prepare_v2(db, sql.c_str(), -1, &s, nullptr);
  if (rc == SQLITE_OK) {
    if (bind) bind(s);
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) row(s);
  }
  if (rc != SQLITE_DONE) error = sqlite_message(db);
  sqlite3_finalize(s);
  return rc == SQLITE_DONE;
}

std::string text_of(sqlite3_stmt* s, int column) {
  const auto* text = reinterpret_cast<const char*>(sqlite3_column_text(s, column));
  return text ? std::string(text, static_cast<std::size_t>(sqlite3_column_bytes(s, column)))
              : std::string();
}

std::string damaged(const std::string& name, const std::string& detail) {
  return one_line(fmt::format(
      "{}: the results store is damaged ({}): it cannot be trusted; run the sweep again into a "
      "new --out",
      name, detail));
}

std::string not_a_store(const std::string& name, const std::string& detail) {
  return one_line(fmt::format("{} is not a sweep's results store ({})", name, detail));
}

// A file SQLite may open as a store: a regular file (no link) that starts with SQLite's
// header. Checked before SQLite sees it, so that nothing is ever written into a file that is
// not a database (an empty file would otherwise become one).
std::string check_file(const fs::path& path) {
  struct stat info {};
  if (::lstat(path.c_str(), &info) != 0)
    return errno == ENOENT
               ? fmt::format("{}: no such results store (run enmpc sweep first)", path.string())
               : one_line(fmt::format("{}: {}", path.string(), os_reason(errno)));
  if (S_ISLNK(info.st_mode))
    return not_a_store(path.string(), "a link; enmpc never follows links in a sweep's folder");
  if (!S_ISREG(info.st_mode)) return not_a_store(path.string(), "not a regular file");
  const int fd = ::open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return one_line(fmt::format("{}: {}", path.string(), os_reason(errno)));
  char header[sizeof kSqliteHeader] = {};
  const ssize_t n = ::read(fd, header, sizeof header);
  ::close(fd);
  if (n != static_cast<ssize_t>(sizeof header) || std::memcmp(header, kSqliteHeader, sizeof header))
    return not_a_store(path.string(), info.st_size == 0 ? "an empty file" : "not an SQLite file");
  return {};
}

// Settings of every connection that change nothing in the file.
bool configure(sqlite3* db, const std::string& name, std::string& error) {
  sqlite3_extended_result_codes(db, 1);
  sqlite3_busy_timeout(db, 10000);
  // No function or virtual table named in the schema runs; pages are checked as they are read.
  return exec(db, "PRAGMA trusted_schema=OFF; PRAGMA cell_size_check=ON;", name, error);
}

}  // namespace

std::string quote_identifier(const std::string& name) {
  std::string q = "\"";
  for (char c : name) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

SweepStore::~SweepStore() {
  sqlite3_finalize(insert_);
  sqlite3_finalize(replace_);
  sqlite3_close(db_);
}

bool SweepStore::step_error(int rc, const std::string& what, std::string& error) {
  if (rc == SQLITE_DONE || rc == SQLITE_ROW || rc == SQLITE_OK) return false;
  error = one_line(fmt::format("{}: {}: {}", name_, what, sqlite_message(db_)));
  return true;
}

std::string SweepStore::check() {
  std::string error;
  std::vector<std::string> problems;
  if (!each_row(
          db_, "PRAGMA quick_check", [&](sqlite3_stmt* s) { problems.push_back(text_of(s, 0)); },
          error))
    return damaged(name_, error);
  if (problems != std::vector<std::string>{"ok"})
    return damaged(name_, problems.empty() ? "quick_check gave nothing" : problems.front());

  // Exactly what create() makes: no other table, index, view or trigger.
  const std::set<std::pair<std::string, std::string>> expected = {
      {"table", "meta"}, {"index", "sqlite_autoindex_meta_1"}, {"table", "points"}};
  std::set<std::pair<std::string, std::string>> schema;
  if (!each_row(
          db_, "SELECT type, name FROM sqlite_schema",
          [&](sqlite3_stmt* s) {
            schema.insert({text_of(s, 0), text_of(s, 1)});
          },
          error))
    return damaged(name_, error);
  for (const auto& [type, object] : schema)
    if (!expected.count({type, object}))
      return not_a_store(name_, fmt::format("it holds the {} '{}'", type, object));
  for (const auto& [type, object] : expected)
    if (!schema.count({type, object}))
      return not_a_store(name_, fmt::format("no {} '{}'", type, object));

  names_.clear();
  bool id_first = false;
  if (!each_row(
          db_, "PRAGMA table_info(points)",
          [&](sqlite3_stmt* s) {
            if (names_.empty())
              id_first = text_of(s, 1) == "id" && text_of(s, 2) == "INTEGER" &&
                         sqlite3_column_int(s, 5) == 1;
            names_.push_back(text_of(s, 1));
          },
          error))
    return damaged(name_, error);
  if (!id_first) return not_a_store(name_, "its first column is not the integer key id");
  for (const char* needed : {"status", "failure", "label"})
    if (std::find(names_.begin(), names_.end(), needed) == names_.end())
      return not_a_store(name_, fmt::format("no column '{}'", needed));

  std::map<std::string, std::string> meta;
  if (!each_row(
          db_, "SELECT key, value FROM meta",
          [&](sqlite3_stmt* s) { meta[text_of(s, 0)] = text_of(s, 1); }, error))
    return damaged(name_, error);
  if (!meta.count("format")) return not_a_store(name_, "no format in its meta table");
  if (meta["format"] == "enmpc-sweep-1")
    return one_line(fmt::format(
        "{}: a results store of an older enmpc (format enmpc-sweep-1): run the sweep again with "
        "this one into a new --out",
        name_));
  if (meta["format"] != kStoreFormat)
    return not_a_store(name_, fmt::format("format '{}', not {}", meta["format"], kStoreFormat));
  for (const char* key : {"version", "points", "spec_hash", "spec"})
    if (!meta.count(key)) return damaged(name_, fmt::format("no {} in its meta table", key));
  version_ = meta["version"];
  spec_ = meta["spec"];
  const std::string& count = meta["points"];
  const auto [end, ec] = std::from_chars(count.data(), count.data() + count.size(), points_);
  if (ec != std::errc() || end != count.data() + count.size() || points_ < 1 || points_ > kMaxSweep)
    return damaged(name_, fmt::format("its point count is '{}'", count));

  // Every row a point of this sweep with a status a sweep writes.
  long outside = -1, rows = 0, bad_status = 0;
  if (!each_row(
          db_,
          "SELECT count(*), (SELECT id FROM points WHERE id < 0 OR id >= ?1 LIMIT 1), (SELECT "
          "count(*) FROM points WHERE status IS NULL OR status NOT IN ('ok', 'failed', "
          "'invalid')) FROM points",
          [&](sqlite3_stmt* s) {
            rows = static_cast<long>(sqlite3_column_int64(s, 0));
            if (sqlite3_column_type(s, 1) != SQLITE_NULL)
              outside = static_cast<long>(sqlite3_column_int64(s, 1));
            bad_status = static_cast<long>(sqlite3_column_int64(s, 2));
          },
          error, [&](sqlite3_stmt* s) { sqlite3_bind_int64(s, 1, points_); }))
    return damaged(name_, error);
  if (outside != -1 || rows > points_)
    return one_line(fmt::format(
        "{}: holds a row of id {}, outside the sweep's points 0..{}: it cannot be trusted; run the "
        "sweep again into a new --out",
        name_, outside, points_ - 1));
  if (bad_status > 0)
    return damaged(name_,
                   fmt::format("{} rows have a status other than ok, failed, invalid", bad_status));
  return {};
}

std::string SweepStore::create(const fs::path& path, const SweepColumns& columns,
                               const std::string& hash, const std::string& spec_text, long points) {
  // Created here (O_EXCL): never an existing file, never through a link.
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) return one_line(fmt::format("cannot create {}: {}", path.string(), os_reason(errno)));
  ::close(fd);
  const std::string name = path.string();
  sqlite3* db = nullptr;
  std::string error;
  bool ok = sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_NOFOLLOW,
                            nullptr) == SQLITE_OK;
  if (!ok) error = one_line(fmt::format("cannot create {}: {}", name, sqlite_message(db)));
  std::string create = "CREATE TABLE points (";
  for (std::size_t i = 0; i < columns.columns.size(); ++i)
    create += (i ? ", " : "") + quote_identifier(columns.columns[i].name) +
              (i == 0 ? " INTEGER PRIMARY KEY" : "");
  create += ");";
  ok = ok && configure(db, name, error) &&
       exec(db,
            "PRAGMA journal_mode=WAL; BEGIN; CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT "
            "NOT NULL); " +
                create,
            name, error);
  sqlite3_stmt* meta = nullptr;
  if (ok &&
      sqlite3_prepare_v2(db, "INSERT INTO meta VALUES (?, ?)", -1, &meta, nullptr) != SQLITE_OK) {
    error = one_line(fmt::format("{}: {}", name, sqlite_message(db)));
    ok = false;
  }
  for (const auto& [key, value] : {std::pair<std::string, std::string>{"spec_hash", hash},
                                   {"spec", spec_text},
                                   {"points", std::to_string(points)},
                                   {"format", kStoreFormat},
                                   {"version", program_version()}}) {
    if (!ok) break;
    sqlite3_bind_text(meta, 1, key.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(meta, 2, value.c_str(), static_cast<int>(value.size()), SQLITE_TRANSIENT);
    if (sqlite3_step(meta) != SQLITE_DONE) {
      error = one_line(fmt::format("{}: {}", name, sqlite_message(db)));
      ok = false;
    }
    sqlite3_reset(meta);
  }
  sqlite3_finalize(meta);
  ok = ok && exec(db, "COMMIT;", name, error);
  // Closing checkpoints the log into the file and removes it.
  if (sqlite3_close(db) != SQLITE_OK && ok) {
    error = fmt::format("cannot close {}", name);
    ok = false;
  }
  if (!ok) {
    for (const char* suffix : {"", "-wal", "-shm", "-journal"}) ::unlink((name + suffix).c_str());
    return error;
  }
  return {};
}

std::unique_ptr<SweepStore> SweepStore::open_resume(const fs::path& path,
                                                    const SweepColumns& columns,
                                                    const std::string& hash, long points,
                                                    std::string& error) {
  if (error = check_file(path); !error.empty()) return nullptr;
  std::unique_ptr<SweepStore> store(new SweepStore);
  store->name_ = path.string();
  const std::string& name = store->name_;
  if (sqlite3_open_v2(path.c_str(), &store->db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_NOFOLLOW,
                      nullptr) != SQLITE_OK) {
    error = one_line(fmt::format("cannot open {}: {}", name, sqlite_message(store->db_)));
    return nullptr;
  }
  sqlite3* db = store->db_;
  if (!configure(db, name, error)) return nullptr;
  if (error = store->check(); !error.empty()) return nullptr;
  if (store->version_ != program_version()) {
    error = one_line(fmt::format(
        "{} was made by {}, this is {}: finish it with that build, or run the sweep into a new "
        "--out",
        name, store->version_, program_version()));
    return nullptr;
  }
  std::string stored_hash;
  if (!each_row(
          db, "SELECT value FROM meta WHERE key = 'spec_hash'",
          [&](sqlite3_stmt* s) { stored_hash = text_of(s, 0); }, error)) {
    error = damaged(name, error);
    return nullptr;
  }
  std::vector<std::string> expected;
  for (const SweepColumn& c : columns.columns) expected.push_back(c.name);
  if (stored_hash != hash || store->points_ != points || store->names_ != expected) {
    error = one_line(fmt::format(
        "{} was made by a different spec (hash {}, this spec {}): resume it with its own spec "
        "or choose another --out",
        name, stored_hash, hash));
    return nullptr;
  }
  if (sqlite3_db_readonly(db, "main") == 1) {
    error = one_line(fmt::format(
        "{} is read-only: --resume cannot add points to it (make it writable, or copy the "
        "folder)",
        name));
    return nullptr;
  }
  // WAL: a commit is one append to the log; NORMAL sync survives the process being killed
  // (a power cut may lose the last commits, never a row's half).
  if (!exec(db, "PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL;", name, error)) return nullptr;
  std::string insert = "INSERT INTO points VALUES (";
  for (std::size_t i = 0; i < columns.columns.size(); ++i) insert += i ? ", ?" : "?";
  insert += ")";
  if (sqlite3_prepare_v2(db, insert.c_str(), -1, &store->insert_, nullptr) != SQLITE_OK ||
      sqlite3_prepare_v2(db, "DELETE FROM points WHERE id = ?", -1, &store->replace_, nullptr) !=
          SQLITE_OK) {
    error = one_line(fmt::format("{}: {}", name, sqlite_message(db)));
    return nullptr;
  }
  return store;
}

std::unique_ptr<SweepStore> SweepStore::open_read(const fs::path& path, std::string& error) {
  if (error = check_file(path); !error.empty()) return nullptr;
  std::unique_ptr<SweepStore> store(new SweepStore);
  store->name_ = path.string();
  if (sqlite3_open_v2(path.c_str(), &store->db_, SQLITE_OPEN_READONLY | SQLITE_OPEN_NOFOLLOW,
                      nullptr) != SQLITE_OK) {
    error = one_line(fmt::format("cannot open {}: {}", store->name_, sqlite_message(store->db_)));
    return nullptr;
  }
  if (!configure(store->db_, store->name_, error)) return nullptr;
  if (error = store->check(); !error.empty()) return nullptr;
  return store;
}

std::unique_ptr<SweepStore> SweepStore::open_bytes(const std::string& bytes,
                                                   const std::string& name, std::string& error) {
  if (bytes.size() < 100 || std::memcmp(bytes.data(), kSqliteHeader, sizeof kSqliteHeader)) {
    error = not_a_store(name, "not an SQLite file");
    return nullptr;
  }
  std::unique_ptr<SweepStore> store(new SweepStore);
  store->name_ = name;
  if (sqlite3_open_v2(":memory:", &store->db_, SQLITE_OPEN_READWRITE, nullptr) != SQLITE_OK) {
    error = one_line(fmt::format("{}: {}", name, sqlite_message(store->db_)));
    return nullptr;
  }
  auto* copy = static_cast<unsigned char*>(sqlite3_malloc64(bytes.size()));
  if (!copy) {
    error = fmt::format("{}: out of memory", name);
    return nullptr;
  }
  std::memcpy(copy, bytes.data(), bytes.size());
  // A database in memory has no WAL: read one written in WAL mode as a rollback-journal one.
  if (copy[18] == 2) copy[18] = 1;
  if (copy[19] == 2) copy[19] = 1;
  if (sqlite3_deserialize(store->db_, "main", copy, static_cast<sqlite3_int64>(bytes.size()),
                          static_cast<sqlite3_int64>(bytes.size()),
                          SQLITE_DESERIALIZE_FREEONCLOSE | SQLITE_DESERIALIZE_READONLY) !=
      SQLITE_OK) {
    error = damaged(name, sqlite_message(store->db_));
    return nullptr;
  }
  if (!configure(store->db_, name, error)) return nullptr;
  if (error = store->check(); !error.empty()) return nullptr;
  return store;
}

bool SweepStore::stored_ids(std::vector<long>& final_ids, std::vector<long>& rerun,
                            std::string& error) {
  final_ids.clear();
  rerun.clear();
  rerun_.clear();
  const std::string prefix = kOutputsNotWritten;
  if (!each_row(
          db_, "SELECT id, status, failure FROM points ORDER BY id",
          [&](sqlite3_stmt* s) {
            const long id = static_cast<long>(sqlite3_column_int64(s, 0));
            if (text_of(s, 1) == "failed" && text_of(s, 2).starts_with(prefix)) {
              rerun.push_back(id);
              rerun_.insert(id);
            } else {
              final_ids.push_back(id);
            }
          },
          error)) {
    error = damaged(name_, error);
    return false;
  }
  return true;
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
  const std::string what = fmt::format("point {}", record.id);
  const bool replace = rerun_.count(record.id) > 0;
  // Outside BEGIN ... COMMIT a single INSERT is its own transaction (autocommit); a row that
  // replaces one is deleted and inserted in one transaction.
  bool failed = replace && !exec(db_, "BEGIN IMMEDIATE", name_, error);
  if (!failed && replace) {
    sqlite3_bind_int64(replace_, 1, record.id);
    failed = step_error(sqlite3_step(replace_), what, error);
    sqlite3_reset(replace_);
  }
  if (!failed) failed = step_error(sqlite3_step(insert_), what, error);
  sqlite3_reset(insert_);
  sqlite3_clear_bindings(insert_);
  if (replace) {
    std::string ignored;
    if (failed) {
      exec(db_, "ROLLBACK", name_, ignored);
    } else {
      failed = !exec(db_, "COMMIT", name_, error);
    }
  }
  if (!failed) rerun_.erase(record.id);
  return !failed;
}

bool SweepStore::rows(std::vector<std::vector<Cell>>& rows, std::string& error) {
  rows.clear();
  if (each_row(
          db_, "SELECT * FROM points ORDER BY id",
          [&](sqlite3_stmt* s) {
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
                case SQLITE_BLOB:
                  row.emplace_back(text_of(s, i));
                  break;
                default:
                  row.emplace_back(std::monostate{});
              }
            }
            rows.push_back(std::move(row));
          },
          error))
    return true;
  rows.clear();
  error = damaged(name_, error);
  return false;
}

void SweepStore::finish() {
  sqlite3_finalize(insert_);
  sqlite3_finalize(replace_);
  insert_ = replace_ = nullptr;
  std::string ignored;
  exec(db_, "PRAGMA journal_mode=DELETE;", name_, ignored);
}

std::string cell_text(const Cell& cell) {
  if (const auto* n = std::get_if<std::int64_t>(&cell)) return std::to_string(*n);
  if (const auto* d = std::get_if<double>(&cell)) return fmt::format("{}", *d);
  if (const auto* t = std::get_if<std::string>(&cell)) return *t;
  return {};
}

std::string cell_field(const Cell& cell) {
  if (const auto* t = std::get_if<std::string>(&cell)) return csv_text(*t);
  return cell_text(cell);
}

std::string results_csv(const std::vector<std::string>& names,
                        const std::vector<std::vector<Cell>>& rows) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i) out += ',';
    out += csv_text(names[i]);
  }
  out += "\r\n";
  for (const std::vector<Cell>& row : rows) {
    for (std::size_t i = 0; i < row.size(); ++i) {
      if (i) out += ',';
      out += cell_field(row[i]);
    }
    out += "\r\n";
  }
  return out;
}

std::string export_results(const fs::path& dir, long* count) {
  std::string error;
  std::unique_ptr<SweepStore> store = SweepStore::open_read(dir / "results.sqlite", error);
  if (!store) return error;
  std::vector<std::vector<Cell>> rows;
  if (!store->rows(rows, error)) return error;
  if (count) *count = static_cast<long>(rows.size());
  return write_file_atomically(dir / "results.csv", results_csv(store->column_names(), rows));
}

}  // namespace enmpc::sim
