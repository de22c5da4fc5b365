#include "crushband/io/run_summary.hpp"

#include <fstream>
#include <nlohmann/json.hpp>

#include "crushband/io/errors.hpp"
#include "crushband/io/text_file.hpp"

namespace crushband::io {

namespace {
// One list of the fields, so the writer and the reader cannot disagree. An optional field may be
// absent or null in a summary written before it existed; the reader keeps its default there.
enum class Field { required, optional };
template <class Record, class Visit>
void for_each_field(Record& r, Visit&& visit) {
  constexpr Field req = Field::required;
  visit("solver", r.solver, req), visit("scene_name", r.scene_name, req), visit("scene_file", r.scene_file, req);
  visit("version", r.version, req), visit("commit", r.commit, req), visit("status", r.status, req);
  visit("reason", r.reason, req), visit("wall_seconds", r.wall_seconds, req), visit("steps", r.steps, req);
  visit("size", r.size, req), visit("target_strain", r.target_strain, req), visit("final_strain", r.final_strain, req);
  visit("peak_differential_stress_Pa", r.peak_differential_stress, req);
  visit("strain_at_peak", r.strain_at_peak, req), visit("max_ekin_over_wext", r.max_ekin_over_wext, req);
  visit("max_ekin_over_work", r.max_ekin_over_work, Field::optional);
  visit("processes", r.processes, Field::optional);
}
}  // namespace

void write_run_record(const std::filesystem::path& file, const RunRecord& record) {
  nlohmann::ordered_json j;
  for_each_field(record, [&](const char* key, const auto& value, Field) { j[key] = value; });
  for (const auto& [phase, seconds] : record.phase_seconds) j["phase_seconds"][phase] = seconds;
  write_text_file(file, j.dump(2) + "\n");
}

namespace {
RunFolder::Use use_of(const OwnedRun::Start& s) {
  return s.resume ? RunFolder::Use::resume : s.overwrite ? RunFolder::Use::overwrite : RunFolder::Use::fresh;
}
}  // namespace

OwnedRun::OwnedRun(const Start& s) : folder_(s.dir, use_of(s)), started_(s.identity) {
  if (!s.resume) write_text_file(s.dir / "scene.toml", s.scene_text);
  const std::filesystem::path file = s.dir / "summary.json";
  if (s.resume && std::filesystem::exists(file)) started_.wall_seconds = read_run_record(file).wall_seconds;
  started_.status = "running", started_.reason.clear();
  write_run_record(file, started_);
}

void OwnedRun::end(RunRecord r, const std::string& status, const std::string& reason) const {
  r.status = status, r.reason = reason;
  r.wall_seconds = started_.wall_seconds + std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  write_run_record(folder_.dir() / "summary.json", r);
}

void OwnedRun::end_after_error(const RunRecord& r, const std::string& status, const std::exception& error) const {
  try {
    end(r, status, error.what());
  } catch (const std::exception&) {  // the error that stopped the run is the one to report
  }
}

RunRecord read_run_record(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw FormatError(file.string() + ": no run summary");
  RunRecord r;
  try {
    const nlohmann::ordered_json j = nlohmann::ordered_json::parse(in);  // phase_seconds in the run's order
    for_each_field(r, [&](const char* key, auto& value, Field field) {
      if (field == Field::required || (j.contains(key) && !j.at(key).is_null())) j.at(key).get_to(value);
    });
    if (j.contains("phase_seconds"))
      for (const auto& [phase, seconds] : j.at("phase_seconds").items())
        r.phase_seconds.emplace_back(phase, seconds.get<double>());
  } catch (const nlohmann::json::exception& e) {
    throw FormatError(file.string() + ": not a run summary (" + e.what() + ")");
  }
  return r;
}

}  // namespace crushband::io
