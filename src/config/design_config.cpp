#include "ermcsi/config/design_config.h"

#include <fmt/format.h>

#include <filesystem>

#include "ermcsi/config/toml_reader.h"
#include "ermcsi/core/limits.h"
#include "ermcsi/core/parse.h"
#include "ermcsi/core/suggest.h"

namespace ermcsi {
namespace {

std::string field(const DesignOverrides& layer, std::string key) {
  if (layer.field_prefix == "--")
    for (char& c : key)
      if (c == '_') c = '-';
  return layer.field_prefix + key;
}

std::string resolve(const DesignOverrides& layer, const std::string& path) {
  const std::filesystem::path p(path);
  if (p.is_absolute() || layer.base_dir.empty()) return path;
  return (std::filesystem::path(layer.base_dir) / p).string();
}

Expected<Eigen::MatrixXd> read_matrix(const DesignOverrides& layer, const std::string& key,
                                      const std::string& path) {
  auto m = read_matrix_file(resolve(layer, path));
  if (!m) return invalid_input(field(layer, key) + ": " + m.message());
  return m;
}

// Value k of a list that holds one value for all joints or one per joint.
double pick(const std::vector<double>& v, std::size_t k) { return v.size() == 1 ? v[0] : v[k]; }

}  // namespace

bool DesignOverrides::sets(const std::string& key) const {
  if (key == "dof") return dof.has_value();
  if (key == "order") return order.has_value();
  if (key == "settling_time") return settling_time.has_value();
  if (key == "wn") return wn.has_value();
  if (key == "zeta") return zeta.has_value();
  if (key == "coeffs") return coeffs.has_value();
  if (key == "d") return d.has_value();
  if (key == "joint") return joints.has_value();
  if (key == "abar") return abar_path.has_value();
  if (key == "q") return q.has_value();
  if (key == "condition_warning") return condition_warning.has_value();
  if (key == "residual_tolerance") return residual_tolerance.has_value();
  return false;
}

Error locate_design_error(const Error& error, const std::vector<const DesignOverrides*>& layers) {
  const std::string& msg = error.message;
  const std::size_t end = msg.find_first_of(":[. ");
  if (end == std::string::npos) return error;
  const std::string key = msg.substr(0, end);
  for (auto it = layers.rbegin(); it != layers.rend(); ++it)
    if ((*it)->sets(key)) return (*it)->locate ? (*it)->locate(error) : error;
  return error;
}

std::vector<std::string> q_words() { return {"paper", "identity"}; }

Status resolve_design_defaults(const std::vector<const DesignOverrides*>& layers,
                               DesignOptions* options, std::vector<std::string>* notes) {
  const DesignOverrides* order_layer = nullptr;
  bool model_given = false, q_given = false;
  for (const DesignOverrides* l : layers) {
    if (l->order) order_layer = l;
    model_given = model_given || l->settling_time || l->wn || l->coeffs || l->joints ||
                  l->abar_path;
    q_given = q_given || l->q.has_value();
  }
  ReferenceModelOptions& model = options->model;
  if (model.order < 1 || model.order > limits::kMaxModelOrder) return Status::Ok();  // Validate
  if (model.order != 2 && !model_given && !model.abar && order_layer)
    return invalid_input(fmt::format(
        "{}: n = {} needs a model of that order: give {} (the characteristic polynomial in "
        "descending powers, e.g. \"[1 6 11 6]\" for poles -1, -2, -3) or {} (settling time, "
        "ω_n and ζ define only second-order models)",
        field(*order_layer, "order"), model.order, field(*order_layer, "coeffs"),
        field(*order_layer, "abar")));
  if (!q_given && options->q == QChoice::kPaper && (model.order != 2 || model.abar)) {
    options->q = QChoice::kIdentity;
    notes->push_back(fmt::format(
        "Q = I, the default for {}: the paper's Q = 2 diag(ω_n, (2d − 1)/ω_n) needs second-order "
        "joint blocks (choose another with q / --q)",
        model.abar ? "a full Ā" : fmt::format("order n = {}", model.order)));
  }
  return Status::Ok();
}

Status apply_design_overrides(const DesignOverrides& layer, DesignOptions* options) {
  ReferenceModelOptions& model = options->model;
  const bool has_ts = layer.settling_time.has_value(), has_wn = layer.wn.has_value();
  const bool has_coeffs = layer.coeffs.has_value(), has_joints = layer.joints.has_value();
  const bool has_abar = layer.abar_path.has_value();
  if (has_ts && has_wn)
    return invalid_input(fmt::format("{}: give either {} or {}, not both",
                                     field(layer, "settling_time"), field(layer, "settling_time"),
                                     field(layer, "wn")));
  if (has_coeffs && (has_ts || has_wn))
    return invalid_input(fmt::format("{}: give either coeffs or {} / {}, not both",
                                     field(layer, "coeffs"), field(layer, "settling_time"),
                                     field(layer, "wn")));
  if (has_abar && (has_ts || has_wn || has_coeffs || has_joints))
    return invalid_input(fmt::format(
        "{}: a full Ā matrix replaces settling_time / wn / coeffs / joint; give only one",
        field(layer, "abar")));
  if (has_joints && (has_ts || has_wn || has_coeffs))
    return invalid_input(fmt::format(
        "{}: per-joint tables replace the top-level settling_time / wn / coeffs; give one",
        field(layer, "joint")));

  // Coefficient lists are whole characteristic polynomials in descending powers of s (leading 1),
  // so the order they imply is their length − 1; refuse any other list before inferring it.
  if (has_coeffs) {
    const std::string problem = characteristic_polynomial_problem(*layer.coeffs);
    if (!problem.empty()) return invalid_input(field(layer, "coeffs") + ": " + problem);
  }
  if (has_joints)
    for (std::size_t k = 0; k < layer.joints->size(); ++k) {
      const JointModelSpec& joint = (*layer.joints)[k];
      if (joint.coeffs.empty()) continue;
      const std::string problem = characteristic_polynomial_problem(joint.coeffs);
      if (!problem.empty())
        return invalid_input(
            fmt::format("{}[{}].coeffs: {}", field(layer, "joint"), k + 1, problem));
    }

  if (layer.dof) model.dof = *layer.dof;
  if (layer.order) {
    model.order = *layer.order;
  } else if (has_coeffs) {
    model.order = static_cast<int>(layer.coeffs->size()) - 1;
  } else if (has_ts || has_wn) {
    model.order = 2;
  } else if (has_joints && !layer.joints->empty()) {
    const JointModelSpec& first = layer.joints->front();
    model.order = first.coeffs.empty() ? 2 : static_cast<int>(first.coeffs.size()) - 1;
  }

  if (has_abar) {
    auto m = read_matrix(layer, "abar", *layer.abar_path);
    if (!m) return m.error();
    model.abar = std::move(*m);
    model.joints.clear();
    if (layer.zeta)
      return invalid_input(fmt::format("{}: has no effect with a full Ā matrix ({})",
                                       field(layer, "zeta"), field(layer, "abar")));
  } else if (has_ts || has_wn) {
    const std::vector<double>& values = has_ts ? *layer.settling_time : *layer.wn;
    const std::string key = has_ts ? "settling_time" : "wn";
    std::size_t count = values.size();
    if (layer.zeta && layer.zeta->size() != 1) {
      if (count != 1 && count != layer.zeta->size())
        return invalid_input(fmt::format("{}: {} values, but {} has {}", field(layer, "zeta"),
                                         layer.zeta->size(), field(layer, key), count));
      count = layer.zeta->size();
    }
    const std::vector<JointModelSpec> previous = model.abar ? std::vector<JointModelSpec>{} : model.joints;
    std::vector<JointModelSpec> joints(count);
    for (std::size_t k = 0; k < count; ++k) {
      JointModelSpec& s = joints[k];
      (has_ts ? s.settling_time : s.wn) = pick(values, k);
      if (layer.zeta)
        s.zeta = pick(*layer.zeta, k);
      else if (previous.size() == 1)
        s.zeta = previous[0].zeta;  // keep a ζ set by the layer below
      else if (k < previous.size())
        s.zeta = previous[k].zeta;
    }
    model.joints = std::move(joints);
    model.abar.reset();
  } else if (has_coeffs) {
    model.joints = {JointModelSpec{std::nullopt, std::nullopt, 1.0, *layer.coeffs}};
    model.abar.reset();
    if (layer.zeta)
      return invalid_input(fmt::format("{}: has no effect with {} (ζ is part of the polynomial)",
                                       field(layer, "zeta"), field(layer, "coeffs")));
  } else if (has_joints) {
    model.joints = *layer.joints;
    model.abar.reset();
    if (layer.zeta)
      return invalid_input(fmt::format("{}: set zeta inside each joint table instead",
                                       field(layer, "zeta")));
  } else if (layer.zeta) {
    if (model.abar)
      return invalid_input(fmt::format("{}: has no effect with a full Ā matrix",
                                       field(layer, "zeta")));
    const std::vector<double>& z = *layer.zeta;
    if (z.size() != 1) {
      if (model.joints.size() == 1) model.joints.resize(z.size(), model.joints[0]);
      if (model.joints.size() != z.size())
        return invalid_input(fmt::format("{}: {} values, but the model has {} joint specs",
                                         field(layer, "zeta"), z.size(), model.joints.size()));
    }
    for (std::size_t k = 0; k < model.joints.size(); ++k) model.joints[k].zeta = pick(z, k);
  }

  if (layer.d) options->d = *layer.d;
  if (layer.q) {
    if (*layer.q == "paper") {
      options->q = QChoice::kPaper;
    } else if (*layer.q == "identity") {
      options->q = QChoice::kIdentity;
    } else {
      // Not a word: a matrix file. A value that names no file is most likely a mistyped word.
      std::error_code ec;
      const std::string path = resolve(layer, *layer.q);
      if (layer.q->find_first_of("/.") == std::string::npos &&
          !std::filesystem::exists(path, ec))
        return invalid_input(fmt::format(
            "{}: '{}' is neither 'paper' nor 'identity' nor an existing matrix file{}",
            field(layer, "q"), *layer.q, did_you_mean(*layer.q, q_words())));
      auto m = read_matrix(layer, "q", *layer.q);
      if (!m) return m.error();
      options->q = QChoice::kExplicit;
      options->q_matrix = std::move(*m);
    }
  }
  if (layer.condition_warning) options->condition_warning = *layer.condition_warning;
  if (layer.residual_tolerance) options->residual_tolerance = *layer.residual_tolerance;
  return Status::Ok();
}

Expected<DesignOverrides> read_design_overrides(const std::string& path) {
  auto doc = TomlDocument::parse_file(path);
  if (!doc) return doc.error();
  TableReader root(*doc);
  std::optional<TableReader> design;
  ERMCSI_RETURN_IF_ERROR(root.get_table("design", &design));
  DesignOverrides layer;
  layer.field_prefix = "design.";
  layer.base_dir = std::filesystem::path(path).parent_path().string();
  if (design) {
    const TableReader& t = *design;
    // The reader points into the document's tree, which the copy of `doc` keeps alive.
    layer.locate = [doc = *doc, reader = t](const Error& e) {
      (void)doc;
      return reader.locate(e);
    };
    auto get_int = [&t](const char* key, std::optional<int>* out) -> Status {
      int v = 0;
      ERMCSI_RETURN_IF_ERROR(t.get_int(key, &v));
      if (t.has(key)) *out = v;
      return Status::Ok();
    };
    auto get_list = [&t](const char* key, bool allow_scalar,
                         std::optional<std::vector<double>>* out) -> Status {
      std::vector<double> v;
      ERMCSI_RETURN_IF_ERROR(allow_scalar ? t.get_number_or_list(key, &v)
                                          : t.get_number_list(key, &v));
      if (t.has(key)) {
        if (v.empty()) return t.error_at(key, "must not be empty");
        *out = std::move(v);
      }
      return Status::Ok();
    };
    auto get_str = [&t](const char* key, std::optional<std::string>* out) -> Status {
      std::string v;
      ERMCSI_RETURN_IF_ERROR(t.get_string(key, &v));
      if (t.has(key)) *out = v;
      return Status::Ok();
    };
    ERMCSI_RETURN_IF_ERROR(get_int("dof", &layer.dof));
    ERMCSI_RETURN_IF_ERROR(get_int("order", &layer.order));
    ERMCSI_RETURN_IF_ERROR(get_list("settling_time", true, &layer.settling_time));
    ERMCSI_RETURN_IF_ERROR(get_list("wn", true, &layer.wn));
    ERMCSI_RETURN_IF_ERROR(get_list("zeta", true, &layer.zeta));
    ERMCSI_RETURN_IF_ERROR(get_list("coeffs", false, &layer.coeffs));
    if (layer.coeffs) {
      const std::string problem = characteristic_polynomial_problem(*layer.coeffs);
      if (!problem.empty()) return t.error_at("coeffs", problem);
    }
    ERMCSI_RETURN_IF_ERROR(get_list("d", true, &layer.d));
    ERMCSI_RETURN_IF_ERROR(get_str("abar", &layer.abar_path));
    ERMCSI_RETURN_IF_ERROR(get_str("q", &layer.q));
    ERMCSI_RETURN_IF_ERROR(t.get_number("condition_warning", &layer.condition_warning));
    ERMCSI_RETURN_IF_ERROR(t.get_number("residual_tolerance", &layer.residual_tolerance));
    std::vector<TableReader> joints;
    ERMCSI_RETURN_IF_ERROR(t.get_table_array("joint", &joints));
    if (t.has("joint")) {
      std::vector<JointModelSpec> specs;
      for (const TableReader& j : joints) {
        JointModelSpec s;
        ERMCSI_RETURN_IF_ERROR(j.get_number("settling_time", &s.settling_time));
        ERMCSI_RETURN_IF_ERROR(j.get_number("wn", &s.wn));
        ERMCSI_RETURN_IF_ERROR(j.get_number("zeta", &s.zeta));
        ERMCSI_RETURN_IF_ERROR(j.get_number_list("coeffs", &s.coeffs));
        if (j.has("coeffs")) {
          const std::string problem = characteristic_polynomial_problem(s.coeffs);
          if (!problem.empty()) return j.error_at("coeffs", problem);
        }
        specs.push_back(std::move(s));
      }
      layer.joints = std::move(specs);
    }
  }
  ERMCSI_RETURN_IF_ERROR(root.finish());
  return layer;
}

Expected<DesignOptions> load_design_config(const std::string& path) {
  auto layer = read_design_overrides(path);
  if (!layer) return layer.error();
  DesignOptions options = DesignOptions::paper();
  ERMCSI_RETURN_IF_ERROR(apply_design_overrides(*layer, &options));
  std::vector<std::string> notes;
  ERMCSI_RETURN_IF_ERROR(resolve_design_defaults({&*layer}, &options, &notes));
  ERMCSI_RETURN_IF_ERROR(options.Validate());
  return options;
}

}  // namespace ermcsi
