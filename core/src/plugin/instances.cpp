#include "plugin/instances.hpp"

#include <span>

namespace haptel::plugin {

const char* status_name(haptel_status s) {
  switch (s) {
    case HAPTEL_OK:
      return "OK";
    case HAPTEL_E_CONFIG:
      return "E_CONFIG";
    case HAPTEL_E_IO:
      return "E_IO";
    case HAPTEL_E_TIMEOUT:
      return "E_TIMEOUT";
    case HAPTEL_E_STATE:
      return "E_STATE";
    case HAPTEL_E_FAULT:
      return "E_FAULT";
    case HAPTEL_E_INTERNAL:
      return "E_INTERNAL";
  }
  return "E_UNKNOWN";
}

ParamSet::ParamSet(std::vector<std::pair<std::string, std::string>> kv) : kv_(std::move(kv)) {
  for (const auto& [k, v] : kv_) values_.push_back({k.c_str(), v.c_str()});
}

namespace {

template <typename VT>
void* create_instance(const PluginInfo& info, const VT* vt, const haptel_host* host, const ParamSet& params) {
  char err[512] = {};
  void* inst = nullptr;
  const haptel_status s = vt->create(host, params.data(), params.size(), &inst, err, sizeof(err));
  if (s != HAPTEL_OK || inst == nullptr)
    throw PluginError(s == HAPTEL_OK ? HAPTEL_E_INTERNAL : s, "plug-in '" + info.name() + "' (" + info.path +
                                                                  ") refused to start [" +
                                                                  status_name(s == HAPTEL_OK ? HAPTEL_E_INTERNAL : s) +
                                                                  "]: " + (err[0] ? err : "no reason given"));
  return inst;
}

std::string error_text(const char* (*last_error)(void*), void* inst) {
  const char* e = last_error(inst);
  return e ? e : "";
}

void check(haptel_status s, const PluginInfo& info, const char* call, const std::string& text) {
  if (s != HAPTEL_OK)
    throw PluginError(s, "plug-in '" + info.name() + "' " + call + " failed [" + status_name(s) +
                             "]: " + (text.empty() ? "no reason given" : text));
}

}  // namespace

BackendInstance::BackendInstance(const PluginInfo& info, const haptel_host* host, const ParamSet& params)
    : info_(info), vt_(static_cast<const haptel_backend_vtable*>(info.descriptor->vtable)) {
  inst_ = create_instance(info, vt_, host, params);
}

BackendInstance::~BackendInstance() {
  if (inst_ == nullptr) return;
  vt_->stop(inst_);
  vt_->destroy(inst_);
}

void BackendInstance::configure(haptel_backend_info& info) {
  info = {};
  info.struct_size = sizeof(info);
  const haptel_status s = vt_->configure(inst_, &info);
  check(s, info_, "configure", last_error());
  if (info.n_joints == 0 || info.n_joints > HAPTEL_MAX_JOINTS)
    throw PluginError(HAPTEL_E_CONFIG,
                      "plug-in '" + info_.name() + "' reports " + std::to_string(info.n_joints) + " joints");
  if (info.period_ns <= 0)
    throw PluginError(HAPTEL_E_CONFIG, "plug-in '" + info_.name() + "' reports a control period of " +
                                           std::to_string(info.period_ns) + " ns");
}

// The call runs before last_error() is read: both as arguments of one call would be unordered.
void BackendInstance::activate() {
  const haptel_status s = vt_->activate(inst_);
  check(s, info_, "activate", last_error());
}

std::string BackendInstance::last_error() const { return error_text(vt_->last_error, inst_); }

bool BackendInstance::has_true_contacts() const {
  return vt_->struct_size >= offsetof(haptel_backend_vtable, true_contacts) + sizeof(void*) &&
         vt_->true_contacts != nullptr;
}

uint32_t BackendInstance::true_contacts(haptel_true_contact* out, uint32_t max) {
  return has_true_contacts() ? vt_->true_contacts(inst_, out, max) : 0;
}

bool BackendInstance::has_task() const {
  return vt_->struct_size >= offsetof(haptel_backend_vtable, task_state) + sizeof(void*) && vt_->task_state != nullptr;
}

haptel_status BackendInstance::task_state(haptel_task_state& out) {
  out = {};
  out.struct_size = sizeof(out);
  return has_task() ? vt_->task_state(inst_, &out) : HAPTEL_OK;
}

InputInstance::InputInstance(const PluginInfo& info, const haptel_host* host, const ParamSet& params)
    : info_(info), vt_(static_cast<const haptel_input_vtable*>(info.descriptor->vtable)) {
  inst_ = create_instance(info, vt_, host, params);
}

InputInstance::~InputInstance() {
  if (inst_ == nullptr) return;
  vt_->stop(inst_);
  vt_->destroy(inst_);
}

void InputInstance::start() {
  const haptel_status s = vt_->start(inst_);
  check(s, info_, "start", last_error());
}

std::string InputInstance::last_error() const { return error_text(vt_->last_error, inst_); }

bool InputInstance::feels() const {
  return vt_->struct_size >= offsetof(haptel_input_vtable, feel) + sizeof(void*) && vt_->feel != nullptr;
}

bool InputInstance::sees() const {
  return vt_->struct_size >= offsetof(haptel_input_vtable, see) + sizeof(void*) && vt_->see != nullptr;
}

HapticInstance::HapticInstance(const PluginInfo& info, const haptel_host* host, const ParamSet& params)
    : info_(info), vt_(static_cast<const haptel_haptic_vtable*>(info.descriptor->vtable)) {
  inst_ = create_instance(info, vt_, host, params);
}

HapticInstance::~HapticInstance() {
  if (inst_ == nullptr) return;
  vt_->stop(inst_);
  vt_->destroy(inst_);
}

std::vector<haptel_haptic_site> HapticInstance::sites() {
  std::vector<haptel_haptic_site> out;
  const uint32_t n = vt_->n_sites(inst_);
  for (uint32_t i = 0; i < n; ++i) {
    haptel_haptic_site site{};
    site.struct_size = sizeof(site);
    const haptel_status s = vt_->site(inst_, i, &site);
    check(s, info_, "site", last_error());
    if (site.n_actuators > HAPTEL_MAX_ACTUATORS)
      throw PluginError(HAPTEL_E_CONFIG, "plug-in '" + info_.name() + "' site " + site.name + " has " +
                                             std::to_string(site.n_actuators) + " actuators (max " +
                                             std::to_string(HAPTEL_MAX_ACTUATORS) + ")");
    out.push_back(site);
  }
  return out;
}

void HapticInstance::start() {
  const haptel_status s = vt_->start(inst_);
  check(s, info_, "start", last_error());
}

std::string HapticInstance::last_error() const { return error_text(vt_->last_error, inst_); }

ResolvedPlugin resolve_plugin(const Registry& registry, const std::string& config_file,
                              const config::PluginBlock& block, int32_t kind) {
  const PluginInfo* info = nullptr;
  try {
    info = &registry.require(block.plugin, kind);
  } catch (const std::runtime_error& e) {
    throw config::ConfigError(config_file + ":" + std::to_string(block.line) + ": " + block.section +
                              ".plugin: " + e.what());
  }
  const auto* d = info->descriptor;
  auto kv =
      config::validate_plugin_params(config_file, block, std::span<const haptel_param_spec>(d->params, d->n_params));
  return {info, ParamSet(std::move(kv))};
}

}  // namespace haptel::plugin
