#include "pipescan/sim/simulation_config.h"

#include <algorithm>
#include <nlohmann/json.hpp>
#include <type_traits>

#include "detail/option_fields.h"
#include "pipescan/sim/emulator/world_config.h"

namespace pipescan::sim {

namespace {

// Keys of [sim.pipe] that are arrays of tables, read element by element (not unknown keys).
constexpr const char* kDeformationKeys[] = {"dent",        "constriction", "ellipse",
                                            "corrugation", "bend",         "deposit"};

template <class T>
void read_section(const io::ConfigFile& config, const std::string& name, T& options,
                  std::vector<std::string>& errors, bool has_deformations = false) {
  io::ConfigSection section = config.section(name);
  detail::visit([&](const char* key, auto& field) { section.read(key, field); }, options);
  if (has_deformations)
    for (const char* key : kDeformationKeys) section.accept(key);
  section.add_errors(validate(options));
  section.append_errors_to(errors);
}

}  // namespace

std::vector<std::string> read_simulation_options(const io::ConfigFile& config, SimulationOptions& options,
                                                 const std::vector<std::string>& also_known) {
  std::vector<std::string> tables = {"sim",         "sim.pipe",   "sim.trajectory",
                                     "sim.ping360", "sim.ping1d", "sim.nav"};
  tables.insert(tables.end(), also_known.begin(), also_known.end());
  std::vector<std::string> errors = config.unknown_tables(tables);  // a misspelt table keeps the defaults
  {
    io::ConfigSection top = config.section("sim");
    detail::visit_top([&](const char* key, auto& field) { top.read(key, field); }, options);
    for (std::string& e : top.errors()) errors.push_back(std::move(e));
  }
  read_section(config, "sim.pipe", options.pipe, errors, true);
  detail::visit_deformations(
      [&](const char* key, auto& list) {
        using Item = typename std::decay_t<decltype(list)>::value_type;
        const std::string base = std::string("sim.pipe.") + key;
        if (!config.has_section(base + "[0]")) return;
        list.clear();
        for (std::size_t i = 0; config.has_section(base + "[" + std::to_string(i) + "]"); ++i) {
          io::ConfigSection item = config.section(base + "[" + std::to_string(i) + "]");
          Item value;
          detail::visit([&](const char* k, auto& field) { item.read(k, field); }, value);
          for (std::string& e : item.errors()) errors.push_back(std::move(e));
          list.push_back(value);
        }
      },
      options.pipe);
  // Rules that span several fields (dent depth vs radius) are checked once the pipe is complete.
  {
    io::ConfigSection pipe = config.section("sim.pipe");
    std::vector<std::string> rules = validate(options.pipe);
    // Scalar rules were already reported by read_section above; keep only the array items'.
    rules.erase(std::remove_if(rules.begin(), rules.end(),
                               [](const std::string& r) { return r.rfind("PipeOptions::", 0) == 0; }),
                rules.end());
    pipe.add_errors(rules);
    for (std::string& e : pipe.errors())
      if (e.find("unknown key") == std::string::npos) errors.push_back(std::move(e));
  }
  read_section(config, "sim.trajectory", options.trajectory, errors);
  read_section(config, "sim.ping360", options.ping360, errors);
  read_section(config, "sim.ping1d", options.ping1d, errors);
  read_section(config, "sim.nav", options.nav, errors);
  if (errors.empty()) {
    // Cross-section rules (validate(SimulationOptions) repeats the per-struct ones, already clean).
    for (std::string& e : validate(options)) errors.push_back(config.file().string() + ": [sim] " + e);
  }
  return errors;
}

io::Result<SimulationOptions> load_simulation_options(const std::filesystem::path& file) {
  io::Result<io::ConfigFile> config = io::ConfigFile::load(file);
  if (!config) return tl::unexpected(config.error());
  SimulationOptions options;
  const std::vector<std::string> errors = read_simulation_options(*config, options, emulator_tables());
  if (!errors.empty()) {
    io::IoError error;
    error.file = file;
    error.offset = io::kWholeFile;
    error.field = "sim";
    for (std::size_t i = 0; i < errors.size(); ++i) error.what += (i ? "\n" : "") + errors[i];
    return tl::unexpected(error);
  }
  return options;
}

std::string to_json(const SimulationOptions& options_in) {
  SimulationOptions o = options_in;  // visit() takes mutable references
  using Json = nlohmann::ordered_json;
  auto fields = [](auto& value) {
    Json j = Json::object();
    detail::visit([&](const char* key, auto& field) { j[key] = field; }, value);
    return j;
  };
  Json sim = Json::object();
  detail::visit_top([&](const char* key, auto& field) { sim[key] = field; }, o);
  Json pipe = fields(o.pipe);
  detail::visit_deformations(
      [&](const char* key, auto& list) {
        Json array = Json::array();
        for (auto& item : list) array.push_back(fields(item));
        pipe[key] = array;
      },
      o.pipe);
  sim["pipe"] = pipe;
  sim["trajectory"] = fields(o.trajectory);
  sim["ping360"] = fields(o.ping360);
  sim["ping1d"] = fields(o.ping1d);
  sim["nav"] = fields(o.nav);
  const Ping360Settings s = ping360_settings(o.ping360);
  Json derived = Json::object();
  derived["ping360_number_of_samples"] = s.number_of_samples;
  derived["ping360_sample_period_ticks"] = s.sample_period_ticks;
  derived["ping360_transmit_duration_us"] = s.transmit_duration_us;
  derived["ping360_range_step_m"] = 0.5 * o.speed_of_sound_m_s * s.sample_period_s();
  Json root = Json::object();
  root["sim"] = sim;
  root["derived"] = derived;
  return root.dump(2) + "\n";
}

}  // namespace pipescan::sim
