#include "eval/report.h"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace stickies::eval {
namespace {

nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json curveJson(const CurveStats& c, bool fiducial) {
  nlohmann::json j;
  j["trials"] = c.trials;
  j["tracked"] = c.tracked;
  j["converged"] = c.converged;
  if (fiducial) j["converged_given_surface"] = num(c.converged_given_surface);
  j["diverged"] = c.diverged;
  j["bailed_out"] = c.bailed_out;
  j["final_rms_median"] = num(c.final_rms_median);
  nlohmann::json arr = nlohmann::json::array();
  for (double v : c.rms_by_iteration) arr.push_back(num(v));
  j["rms_by_iteration"] = arr;
  return j;
}

std::ofstream open(const std::string& path) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot write");
  return f;
}

std::string sf(const ResultRow& r) {
  if (!r.interference) return "";
  std::ostringstream o;
  o << r.sigma_f;
  return o.str();
}

}  // namespace

Headline headline(const std::vector<ResultRow>& rows, Method m, bool interference, double sigma_f, double sigma_s) {
  Headline h;
  double conv_trials = 0.0;
  int tracked = 0;
  for (const ResultRow& r : rows) {
    if (r.method != m || r.interference != interference || r.sigma_s != sigma_s) continue;
    if (interference && r.sigma_f != sigma_f) continue;
    h.surface_converged += r.surface.converged;
    if (r.fiducial) {
      h.fiducial_converged += r.fiducial->converged;
      // Pooled over the rows: converged / tracked trials.
      conv_trials += r.fiducial->converged * r.fiducial->trials;
      tracked += r.fiducial->tracked;
      // NaN: no trial of the row tracked the fiducial (its surface always
      // diverged); that row has no median to average.
      if (!std::isnan(r.fiducial->final_rms_median)) {
        h.fiducial_median += r.fiducial->final_rms_median;
        ++h.median_rows;
      }
    }
    ++h.rows;
  }
  if (h.rows) {
    h.surface_converged /= h.rows;
    h.fiducial_converged /= h.rows;
  }
  h.fiducial_converged_given_surface = tracked ? conv_trials / tracked : std::numeric_limits<double>::quiet_NaN();
  h.fiducial_median = h.median_rows ? h.fiducial_median / h.median_rows : std::numeric_limits<double>::quiet_NaN();
  return h;
}

void writeOutputs(const std::string& dir, const Protocol& p, const std::vector<ResultRow>& rows, double seconds) {
  nlohmann::json results = nlohmann::json::array();
  for (const ResultRow& r : rows) {
    nlohmann::json j;
    j["method"] = toString(r.method);
    j["texture"] = r.texture;
    j["polarity"] = r.polarity;
    j["interference"] = r.interference;
    j["sigma_f"] = r.interference ? nlohmann::json(r.sigma_f) : nlohmann::json(nullptr);
    j["sigma_s"] = r.sigma_s;
    j["trials"] = r.trials;
    j["surface"] = curveJson(r.surface, false);
    if (r.fiducial) {
      j["fiducial"] = curveJson(*r.fiducial, true);
    } else {
      j["fiducial"] = nullptr;
    }
    results.push_back(j);
  }
  nlohmann::json summary;
  summary["results"] = results;
  nlohmann::json textures = nlohmann::json::object();
  for (const auto& t : p.textures) textures[t.name] = t.path;
  summary["protocol"] = {{"trials", p.trials},         {"captures", p.captures},
                         {"iterations", p.iterations}, {"seed", p.seed},
                         {"sigma_f", p.sigma_f},       {"sigma_s", p.sigma_s},
                         {"textures", textures},       {"surface_converged_px", p.surface_converged_px},
                         {"fiducial_converged_px", p.fiducial_converged_px},
                         {"erosion_px", p.surface.erosion_px}};
  summary["seconds"] = seconds;
  open(dir + "/summary.json") << summary.dump(1) << "\n";

  auto key = [](const ResultRow& r) {
    return std::string(toString(r.method)) + "," + r.texture + "," + r.polarity + "," + (r.interference ? "1" : "0") +
           "," + sf(r) + "," + [&] {
             std::ostringstream o;
             o << r.sigma_s;
             return o.str();
           }();
  };
  {
    std::ofstream f = open(dir + "/rms_surface.csv");
    f << "method,texture,polarity,interference,sigma_f,sigma_s,iteration,rms_px\n";
    for (const ResultRow& r : rows)
      for (size_t i = 0; i < r.surface.rms_by_iteration.size(); ++i)
        f << key(r) << "," << i << "," << r.surface.rms_by_iteration[i] << "\n";
  }
  {
    std::ofstream f = open(dir + "/rms_fiducial.csv");
    f << "method,texture,polarity,interference,sigma_f,sigma_s,iteration,rms_px\n";
    for (const ResultRow& r : rows)
      if (r.fiducial)
        for (size_t i = 0; i < r.fiducial->rms_by_iteration.size(); ++i)
          f << key(r) << "," << i << "," << r.fiducial->rms_by_iteration[i] << "\n";
  }
  {
    std::ofstream f = open(dir + "/convergence.csv");
    f << "method,texture,polarity,interference,sigma_f,sigma_s,trials,surface_converged,surface_diverged,"
         "surface_bailed_out,surface_final_median_px,fiducial_tracked,fiducial_converged,"
         "fiducial_converged_given_surface,fiducial_diverged,fiducial_bailed_out,fiducial_final_median_px\n";
    for (const ResultRow& r : rows) {
      f << key(r) << "," << r.trials << "," << r.surface.converged << "," << r.surface.diverged << ","
        << r.surface.bailed_out << "," << r.surface.final_rms_median;
      if (r.fiducial)
        f << "," << r.fiducial->tracked << "," << r.fiducial->converged << "," << r.fiducial->converged_given_surface
          << "," << r.fiducial->diverged << "," << r.fiducial->bailed_out << "," << r.fiducial->final_rms_median;
      else
        f << ",,,,,,";
      f << "\n";
    }
  }

  std::ofstream md = open(dir + "/report.md");
  md << std::fixed << std::setprecision(2);
  md << "# Tracking evaluation (paper sec. 5, virtual rig)\n\n";
  md << "Textures:";
  for (const auto& t : p.textures) md << " " << t.name << " (`" << t.path << "`)";
  md << ". " << p.trials << " trials per condition, " << p.captures << " captures per kind, " << p.iterations
     << " iterations, seed " << p.seed << ", " << std::setprecision(0) << seconds << " s.\n\n"
     << std::setprecision(2);
  md << "Converged: final RMS < " << p.surface_converged_px << " px (surface), < " << p.fiducial_converged_px
     << " px (fiducial), and the tracker did not bail out (ESM status invalid or diverged). Frequencies divide by "
        "all trials, as the paper does: a trial whose surface diverged (final > initial, or a bail-out) has no "
        "fiducial tracking and counts as not converged. 'given surface' divides the fiducial's by the trials whose "
        "surface did not diverge. `refined` runs two passes (proposed, the fiducial, the mask at that fiducial, the "
        "surface again): twice the tracking work. Values are means over textures and polarities.\n\n";
  for (const bool interf : {true, false}) {
    bool any = false;
    for (const auto& r : rows) any |= r.interference == interf;
    if (!any) continue;
    md << (interf ? "## With fiducial interference\n\n" : "## Without interference (all-on images)\n\n");
    md << "| method | sigma_f |";
    for (double s : p.sigma_s) md << " surface conv. (sigma_s=" << std::setprecision(0) << s << ")"
                                  << std::setprecision(2) << " |";
    if (interf) {
      for (double s : p.sigma_s)
        md << " fiducial conv. (sigma_s=" << std::setprecision(0) << s << ")" << std::setprecision(2) << " |";
      for (double s : p.sigma_s)
        md << " fiducial conv. given surface (sigma_s=" << std::setprecision(0) << s << ")" << std::setprecision(2)
           << " |";
    }
    if (interf) md << " fiducial median px, tracked trials (sigma_s=" << std::setprecision(0)
                   << p.sigma_s.front() << std::setprecision(2) << ") |";
    md << "\n|---|---|";
    for (size_t i = 0; i < p.sigma_s.size() * (interf ? 3 : 1) + (interf ? 1 : 0); ++i) md << "---|";
    md << "\n";
    for (Method m : p.methods) {
      const std::vector<double> fs = interf ? p.sigma_f : std::vector<double>{0.0};
      for (double f : fs) {
        md << "| " << toString(m) << " | " << (interf ? std::to_string(static_cast<int>(f)) : "-") << " |";
        for (double s : p.sigma_s) md << " " << headline(rows, m, interf, f, s).surface_converged << " |";
        if (interf) {
          for (double s : p.sigma_s) md << " " << headline(rows, m, interf, f, s).fiducial_converged << " |";
          for (double s : p.sigma_s)
            md << " " << headline(rows, m, interf, f, s).fiducial_converged_given_surface << " |";
          md << " " << headline(rows, m, interf, f, p.sigma_s.front()).fiducial_median << " |";
        }
        md << "\n";
      }
    }
    md << "\n";
  }
  md << "## Figures (scripts/plot_eval.py)\n\n"
     << "- `rms_surface_no_interference.png`: surface RMS vs iteration, all-on images (paper Fig. 8)\n"
     << "- `cfreq_surface_no_interference.png`: surface convergence frequency, all-on images (Fig. 9)\n"
     << "- `rms_surface.png`: surface RMS vs iteration per sigma_f (Fig. 10)\n"
     << "- `rms_fiducial.png`: fiducial RMS vs iteration per sigma_f (Fig. 11)\n"
     << "- `cfreq_surface.png`, `cfreq_fiducial.png`: convergence frequency per method, sigma_f, sigma_s (Figs. 12, "
        "13)\n"
     << "- `cfreq_surface_by_texture.png`, `cfreq_fiducial_by_texture.png`: per texture (Figs. 14, 15)\n\n"
     << "Data: `summary.json`, `rms_surface.csv`, `rms_fiducial.csv`, `convergence.csv`.\n";
}

}  // namespace stickies::eval
