#include "predictor/model.h"

#include <algorithm>
#include <cmath>
#include <span>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/array_file.h"
#include "core/error.h"
#include "core/log.h"

namespace futureloc::predictor {
namespace {

constexpr std::string_view kMagic("\x89" "FLMODL\n", 8);

nlohmann::json EgoSpaceToJson(const EgoSpaceOptions& o) {
  return {{"radial_samples", o.radial_samples}, {"angular_samples", o.angular_samples}, {"r_min", o.r_min},
          {"r_max", o.r_max}, {"theta_min", o.theta_min}, {"theta_max", o.theta_max}, {"phi_max", o.phi_max},
          {"occlusion_tolerance", o.occlusion_tolerance},
          {"occlusion_tolerance_per_metre", o.occlusion_tolerance_per_metre}};
}

template <typename T>
T Get(const nlohmann::json& j, const char* key, const std::string& source) {
  const auto it = j.find(key);
  if (it == j.end()) throw InputError(source, fmt::format("the header lacks '{}'", key));
  try {
    return it->get<T>();
  } catch (const nlohmann::json::exception&) {
    throw InputError(source, fmt::format("the header's '{}' has the wrong type", key));
  }
}

EgoSpaceOptions EgoSpaceFromJson(const nlohmann::json& j, const std::string& source) {
  if (!j.is_object()) throw InputError(source, "the header's egospace options are not an object");
  EgoSpaceOptions o;
  o.radial_samples = Get<int>(j, "radial_samples", source);
  o.angular_samples = Get<int>(j, "angular_samples", source);
  o.r_min = Get<double>(j, "r_min", source);
  o.r_max = Get<double>(j, "r_max", source);
  o.theta_min = Get<double>(j, "theta_min", source);
  o.theta_max = Get<double>(j, "theta_max", source);
  o.phi_max = Get<double>(j, "phi_max", source);
  o.occlusion_tolerance = Get<double>(j, "occlusion_tolerance", source);
  o.occlusion_tolerance_per_metre = Get<double>(j, "occlusion_tolerance_per_metre", source);
  try {
    o.Check();
  } catch (const InputError& e) {
    throw InputError(source, e.what());
  }
  return o;
}

double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

}  // namespace

int PitchBins::BinOf(double pitch_rad) const {
  const double degrees = pitch_rad * 180.0 / M_PI;
  int bin = 0;
  while (bin < static_cast<int>(edges_deg.size()) && degrees >= edges_deg[static_cast<size_t>(bin)]) ++bin;
  return bin;
}

void PitchBins::Check() const {
  if (edges_deg.size() > 15) throw InputError("pitch bins", "at most 16 bins");
  for (size_t i = 0; i < edges_deg.size(); ++i)
    if (!std::isfinite(edges_deg[i]) || std::abs(edges_deg[i]) > 90.0 || (i > 0 && edges_deg[i] <= edges_deg[i - 1]))
      throw InputError("pitch bins", "edges must be finite, ascending and within [-90, 90] degrees");
}

void ModelOptions::Check() const {
  egospace.Check();
  trajectory.Check();
  pitch_bins.Check();
  if (!(variance_target > 0.0 && variance_target <= 1.0) || max_components < 1 || max_components > 200 ||
      components < 0 || components > 200)
    throw InputError("model options", "variance target in (0, 1], components in [0, 200], max components in [1, 200]");
  if (basis == BasisKind::kDct && (components < 2 || components % 2 != 0))
    throw InputError("model options", "DCT bases need an even number of components (2 or more)");
  if (projection_dims < 1 || projection_dims > egospace.Cells())
    throw InputError("model options", fmt::format("projection dims {} must lie in [1, {}]", projection_dims,
                                                  egospace.Cells()));
  if (!std::isfinite(coefficient_margin) || coefficient_margin < 0.0 || coefficient_margin > 10.0)
    throw InputError("model options", "coefficient margin must lie in [0, 10]");
}

size_t Model::size() const {
  size_t n = 0;
  for (const ModelBin& bin : bins_) n += bin.size();
  return n;
}

Model Model::Train(const std::vector<TrainingSample>& samples, const ModelOptions& options) {
  options.Check();
  const int cells = options.egospace.Cells();
  const int f = options.trajectory.Points();
  if (samples.size() < 3) throw InputError("training set", fmt::format("{} samples; need at least 3", samples.size()));
  for (size_t s = 0; s < samples.size(); ++s) {
    const TrainingSample& sample = samples[s];
    if (sample.egospace.size() != static_cast<size_t>(cells) || sample.trajectory.size() != 2 * f)
      throw InputError("training set", fmt::format("sample {} has {} map values and {} trajectory values; the model "
                                                   "needs {} and {}", sample.id, sample.egospace.size(),
                                                   sample.trajectory.size(), cells, 2 * f));
    if (!sample.trajectory.allFinite() || !std::isfinite(sample.pitch))
      throw InputError("training set", fmt::format("sample {} has a non-finite trajectory or pitch", sample.id));
    for (float v : sample.egospace)
      if (!std::isfinite(v) || v < 0.0f || v > options.egospace.phi_max + 1e-6)
        throw InputError("training set", fmt::format("sample {} has an EgoSpace value {} outside [0, phi_max]",
                                                     sample.id, v));
  }
  Model model;
  model.options_ = options;
  Eigen::MatrixXd trajectories(static_cast<Eigen::Index>(samples.size()), 2 * f);
  for (size_t s = 0; s < samples.size(); ++s) trajectories.row(static_cast<Eigen::Index>(s)) = samples[s].trajectory.transpose();
  if (options.basis == BasisKind::kPca) {
    model.basis_ = options.components > 0 ? TrajectoryBasis::LearnPcaWithComponents(trajectories, options.components)
                                          : TrajectoryBasis::LearnPca(trajectories, options.variance_target,
                                                                      options.max_components);
  } else {
    model.basis_ = TrajectoryBasis::Dct(trajectories, options.components);
  }
  const int k = model.basis_.components();
  LogInfo("trajectory bases: {} {} components ({:.4f} of the variance)", k, BasisKindName(options.basis),
          model.basis_.cumulative_explained()(k - 1));

  // Coefficients, their box, and the median speed.
  Eigen::MatrixXd betas = (trajectories.rowwise() - model.basis_.mean().transpose()) * model.basis_.basis();
  const Eigen::VectorXd low = betas.colwise().minCoeff().transpose(), high = betas.colwise().maxCoeff().transpose();
  const Eigen::VectorXd margin = options.coefficient_margin * (high - low);
  model.beta_lower_ = low - margin;
  model.beta_upper_ = high + margin;
  std::vector<double> speeds;
  speeds.reserve(samples.size());
  for (const TrainingSample& sample : samples) {
    double length = std::hypot(sample.trajectory(0), sample.trajectory(1));
    for (int i = 1; i < f; ++i)
      length += std::hypot(sample.trajectory(2 * i) - sample.trajectory(2 * i - 2),
                           sample.trajectory(2 * i + 1) - sample.trajectory(2 * i - 1));
    speeds.push_back(length / options.trajectory.horizon_s);
  }
  model.median_speed_ = Median(speeds);

  // Per pitch bin: maps, coefficients, reference costs.
  const int bin_count = options.pitch_bins.count();
  std::vector<std::vector<size_t>> members(static_cast<size_t>(bin_count));
  for (size_t s = 0; s < samples.size(); ++s)
    members[static_cast<size_t>(options.pitch_bins.BinOf(samples[s].pitch))].push_back(s);
  model.bins_.resize(static_cast<size_t>(bin_count));
  for (int b = 0; b < bin_count; ++b) {
    const std::vector<size_t>& rows = members[static_cast<size_t>(b)];
    ModelBin& bin = model.bins_[static_cast<size_t>(b)];
    const auto n = static_cast<Eigen::Index>(rows.size());
    FeatureMatrix features(n, cells);
    bin.betas.resize(n, k);
    bin.reference_costs.resize(n, f);
    bin.sample_ids.resize(rows.size());
    for (Eigen::Index r = 0; r < n; ++r) {
      const TrainingSample& sample = samples[rows[static_cast<size_t>(r)]];
      std::copy(sample.egospace.begin(), sample.egospace.end(), features.row(r).data());
      const Eigen::VectorXd beta = betas.row(static_cast<Eigen::Index>(rows[static_cast<size_t>(r)])).transpose();
      bin.betas.row(r) = beta.cast<float>().transpose();
      // The paper's phi~_D(B_i beta_D): the training map along the
      // training trajectory's basis reconstruction.
      const EgoSpaceMap map(options.egospace, sample.egospace);
      for (int i = 0; i < f; ++i) {
        const Eigen::Vector2d p = model.basis_.Point(beta, i);
        bin.reference_costs(r, i) = static_cast<float>(map.Evaluate(p.x(), p.y()));
      }
      bin.sample_ids[static_cast<size_t>(r)] = sample.id;
    }
    KnnIndex::Options index_options;
    index_options.projection_dims = options.projection_dims;
    bin.index.Build(std::move(features), index_options);
    LogInfo("pitch bin {}: {} samples", b, n);
  }
  return model;
}

void Model::Save(const std::filesystem::path& path) const {
  ArrayFileWriter writer(std::string(kMagic), kModelFormatVersion);
  nlohmann::json& h = writer.header();
  const int f = basis_.points(), k = basis_.components(), cells = options_.egospace.Cells();
  h["format"] = "futureloc-model";
  h["version"] = kModelFormatVersion;
  h["egospace"] = EgoSpaceToJson(options_.egospace);
  h["trajectory"] = {{"horizon_s", options_.trajectory.horizon_s}, {"rate_hz", options_.trajectory.rate_hz}};
  h["pitch_bin_edges_deg"] = options_.pitch_bins.edges_deg;
  h["basis"] = {{"kind", BasisKindName(basis_.kind())}, {"components", k}, {"variance_target", options_.variance_target}};
  h["projection_dims"] = options_.projection_dims;
  h["coefficient_margin"] = options_.coefficient_margin;
  h["median_speed"] = median_speed_;
  nlohmann::json bin_sizes = nlohmann::json::array();
  for (const ModelBin& bin : bins_) bin_sizes.push_back(bin.size());
  h["bin_sizes"] = bin_sizes;
  const auto uf = static_cast<uint64_t>(f), uk = static_cast<uint64_t>(k), ucells = static_cast<uint64_t>(cells);
  writer.AddF64("basis.mean", basis_.mean().data(), {2 * uf});
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> vectors = basis_.basis();
  writer.AddF64("basis.vectors", vectors.data(), {2 * uf, uk});
  writer.AddF64("basis.cumulative_explained", basis_.cumulative_explained().data(), {uk});
  writer.AddF64("beta.lower", beta_lower_.data(), {uk});
  writer.AddF64("beta.upper", beta_upper_.data(), {uk});
  for (size_t b = 0; b < bins_.size(); ++b) {
    const ModelBin& bin = bins_[b];
    const std::string prefix = fmt::format("bin{}.", b);
    const auto n = static_cast<uint64_t>(bin.size());
    const auto m = static_cast<uint64_t>(bin.index.projection().cols());
    writer.AddF32(prefix + "egospace", bin.index.features().data(), {n, ucells});
    writer.AddF32(prefix + "betas", bin.betas.data(), {n, uk});
    writer.AddF32(prefix + "reference_costs", bin.reference_costs.data(), {n, uf});
    writer.AddU64(prefix + "ids", bin.sample_ids.data(), {n});
    writer.AddF32(prefix + "index_mean", bin.index.mean().data(), {ucells});
    const FeatureMatrix projection = bin.index.projection();  // row-major copy
    writer.AddF32(prefix + "index_projection", projection.data(), {ucells, m});
    writer.AddF32(prefix + "index_projected", bin.index.projected().data(), {n, m});
    h["bin_projection_dims"].push_back(m);
  }
  writer.Write(path);
}

Model Model::Load(const std::filesystem::path& path) {
  const ArrayFileReader reader(path, kMagic, kModelFormatVersion, "futureloc model");
  const std::string source = path.string();
  const nlohmann::json& h = reader.header();
  if (h.value("format", std::string()) != "futureloc-model") throw InputError(source, "not a futureloc model header");
  Model model;
  ModelOptions& o = model.options_;
  o.egospace = EgoSpaceFromJson(h.value("egospace", nlohmann::json()), source);
  const nlohmann::json trajectory = h.value("trajectory", nlohmann::json::object());
  o.trajectory.horizon_s = Get<double>(trajectory, "horizon_s", source);
  o.trajectory.rate_hz = Get<double>(trajectory, "rate_hz", source);
  o.pitch_bins.edges_deg = Get<std::vector<double>>(h, "pitch_bin_edges_deg", source);
  const nlohmann::json basis = h.value("basis", nlohmann::json::object());
  const std::string kind = Get<std::string>(basis, "kind", source);
  if (kind != "pca" && kind != "dct") throw InputError(source, fmt::format("unknown basis kind '{}'", kind));
  o.basis = kind == "pca" ? BasisKind::kPca : BasisKind::kDct;
  const int k = Get<int>(basis, "components", source);
  o.components = k;
  o.variance_target = Get<double>(basis, "variance_target", source);
  o.projection_dims = Get<int>(h, "projection_dims", source);
  o.coefficient_margin = Get<double>(h, "coefficient_margin", source);
  try {
    o.Check();
  } catch (const InputError& e) {
    throw InputError(source, e.what());
  }
  model.median_speed_ = Get<double>(h, "median_speed", source);
  if (!std::isfinite(model.median_speed_) || model.median_speed_ < 0.0)
    throw InputError(source, "the median speed is not a finite non-negative number");
  const int f = o.trajectory.Points(), cells = o.egospace.Cells();
  if (k < 1 || k > 2 * f) throw InputError(source, fmt::format("{} components for {} trajectory points", k, f));
  const auto uf = static_cast<uint64_t>(f), uk = static_cast<uint64_t>(k), ucells = static_cast<uint64_t>(cells);
  const auto finite = [&](const auto& values, const std::string& name) {
    for (const auto v : values)
      if (!std::isfinite(v)) throw InputError(source, fmt::format("array '{}' holds NaN or infinity", name));
  };
  const std::vector<double> mean = reader.F64("basis.mean", {2 * uf});
  const std::vector<double> vectors = reader.F64("basis.vectors", {2 * uf, uk});
  const std::vector<double> explained = reader.F64("basis.cumulative_explained", {uk});
  const std::vector<double> lower = reader.F64("beta.lower", {uk}), upper = reader.F64("beta.upper", {uk});
  finite(mean, "basis.mean");
  finite(vectors, "basis.vectors");
  finite(lower, "beta.lower");
  finite(upper, "beta.upper");
  const Eigen::MatrixXd basis_matrix =
      Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(vectors.data(), 2 * f, k);
  if (!(basis_matrix.transpose() * basis_matrix).isIdentity(1e-6))
    throw InputError(source, "the trajectory bases are not orthonormal");
  model.basis_ = TrajectoryBasis(o.basis, Eigen::Map<const Eigen::VectorXd>(mean.data(), 2 * f), basis_matrix,
                                 Eigen::Map<const Eigen::VectorXd>(explained.data(), k));
  model.beta_lower_ = Eigen::Map<const Eigen::VectorXd>(lower.data(), k);
  model.beta_upper_ = Eigen::Map<const Eigen::VectorXd>(upper.data(), k);
  if ((model.beta_lower_.array() > model.beta_upper_.array()).any())
    throw InputError(source, "the coefficient box has a lower bound above its upper bound");
  const std::vector<uint64_t> bin_sizes = Get<std::vector<uint64_t>>(h, "bin_sizes", source);
  const std::vector<uint64_t> projection_dims = Get<std::vector<uint64_t>>(h, "bin_projection_dims", source);
  if (bin_sizes.size() != static_cast<size_t>(o.pitch_bins.count()) || projection_dims.size() != bin_sizes.size())
    throw InputError(source, fmt::format("{} bins stored for {} pitch bins", bin_sizes.size(), o.pitch_bins.count()));
  model.bins_.resize(bin_sizes.size());
  for (size_t b = 0; b < bin_sizes.size(); ++b) {
    const std::string prefix = fmt::format("bin{}.", b);
    const uint64_t n = bin_sizes[b], m = projection_dims[b];
    if (m < 1 || m > ucells) throw InputError(source, fmt::format("bin {} has {} projection dims", b, m));
    ModelBin& bin = model.bins_[b];
    const std::span<const float> features = reader.F32View(prefix + "egospace", {n, ucells});
    for (float v : features)
      if (!(v >= 0.0f && v <= o.egospace.phi_max + 1e-6))  // also refuses NaN
        throw InputError(source, fmt::format("array '{}egospace' holds a value outside [0, phi_max]", prefix));
    const std::span<const float> betas = reader.F32View(prefix + "betas", {n, uk});
    const std::span<const float> costs = reader.F32View(prefix + "reference_costs", {n, uf});
    const std::span<const float> index_mean = reader.F32View(prefix + "index_mean", {ucells});
    const std::span<const float> projection = reader.F32View(prefix + "index_projection", {ucells, m});
    const std::span<const float> projected = reader.F32View(prefix + "index_projected", {n, m});
    finite(betas, prefix + "betas");
    finite(costs, prefix + "reference_costs");
    finite(index_mean, prefix + "index_mean");
    finite(projection, prefix + "index_projection");
    finite(projected, prefix + "index_projected");
    const Eigen::Map<const FeatureMatrix> projection_matrix(projection.data(), cells, static_cast<Eigen::Index>(m));
    if (!(projection_matrix.transpose() * projection_matrix).isIdentity(1e-3f))
      throw InputError(source, fmt::format("bin {}'s retrieval projection is not orthonormal", b));
    bin.sample_ids = reader.U64(prefix + "ids", {n});
    const auto rows = static_cast<Eigen::Index>(n);
    bin.betas = Eigen::Map<const FeatureMatrix>(betas.data(), rows, k);
    bin.reference_costs = Eigen::Map<const FeatureMatrix>(costs.data(), rows, f);
    if (!bin.index.Restore(Eigen::Map<const FeatureMatrix>(features.data(), rows, cells),
                           Eigen::Map<const Eigen::VectorXf>(index_mean.data(), cells), projection_matrix,
                           Eigen::Map<const FeatureMatrix>(projected.data(), rows, static_cast<Eigen::Index>(m))))
      throw InputError(source, fmt::format("bin {}'s projected coordinates do not match its maps", b));
  }
  if (model.size() == 0) throw InputError(source, "the model holds no training samples");
  return model;
}

}  // namespace futureloc::predictor
