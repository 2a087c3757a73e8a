// shaker-fit: noise strength and mean-field onset of measured patterns from a fit of the stochastic
// Swift-Hohenberg model (seed paper §IV.B, Figs. 5 and 6; physics.md §C.5; docs/fit.md).
//
// Three parameters: the noise F, the onset delay delta_eps_c (-> Gamma_c^MF = Gamma_c^LR/(1 + delta_eps_c))
// and a scale s with <psi^2>_data = s <psi^2>_SH(eps), eps = (Gamma - Gamma_c^MF)/Gamma_c^MF. For each F
// of a grid the SH sweep over eps is run here (the runs dealt to the ranks, each an independent SH run
// on one rank, sh_* options as for shaker-sh) or read from a sweep CSV made by tools/sh_sweep.py (a job
// array); R^2(F) is minimised. Output: <output>/fit.h5 (provenance, the R^2(F) curve, the SH curves,
// the data, the result), <output>/fit.csv (R^2(F)), one summary line.
//
// Sample runs:
//   mpiexec -n 2 shaker-fit -fit_data runs/md-onset/curves.csv -output runs/fit
//     (CSV columns gamma, psi2, pmax[, psi2_sem, pmax_sem])
//   mpiexec -n 2 shaker-fit -fit_data runs/md-onset -output runs/fit
//     (a scan directory: */results.h5 with a summary)
//   mpiexec -n 2 shaker-fit -fit_data runs/md-onset,runs/md-onset-seed2 -output runs/fit
//     (several scans; runs at the same Gamma averaged)
//   shaker-fit -fit_data curves.csv -fit_sh_sweep runs/sh-sweep/sweep.csv -output runs/fit
//   tools/sh_fit_plot.py runs/fit   (the R^2(F) curve, Fig. 6, and the fitted curves, Fig. 5)
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core/app.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "core/parameters.hpp"
#include "core/run_control.hpp"
#include "io/h5file.hpp"
#include "io/provenance.hpp"
#include "pattern/pattern.hpp"
#include "sh/fit.hpp"
#include "sh/fit_runner.hpp"
#include "sh/parameters.hpp"

namespace {

using core::Range;

const core::ParamTable& fit_table() {
  static const core::ParamTable t = [] {
    core::ParamTable p("SH fit of measured <psi^2>(Gamma), P_max(Gamma) curves", "fit_");
    p.text("data", "",
           "measured curves: CSVs (gamma, psi2, pmax[, psi2_sem, pmax_sem]) or directories of results.h5, "
           "comma-separated; runs at the same Gamma (other seeds) are averaged")
        .text("sh_sweep", "",
              "SH sweep CSV of tools/sh_sweep.py (columns eps, noise, psi2_mean, ...); empty: run SH here")
        .real("noise_min", 3e-3, "1", "smallest F of the grid", Range::positive())
        .real("noise_max", 4.8e-2, "1", "largest F of the grid", Range::positive())
        .integer("noise_count", 9, "1", "F values, log-spaced", Range::closed(3, 1000))
        .real("eps_min", -0.2, "1", "SH sweep: smallest eps", Range::closed(-10, 10))
        .real("eps_max", 0.2, "1", "SH sweep: largest eps", Range::closed(-10, 10))
        .real("eps_step", 0.01, "1", "SH sweep: eps spacing", Range::positive(10))
        .integer("repeats", 1, "1", "SH runs (seeds) averaged per (F, eps)", Range::closed(1, 1000))
        .real("gamma_lr", 0, "1", "Gamma_c^LR (0: the steepest rise of the measured onset observable)",
              Range::nonnegative())
        .choice("onset", "pmax", {"pmax", "psi2"},
                "observable whose steepest rise marks the onsets (delta_eps_c in SH, Gamma_c^LR in the data): P_max, "
                "or log <psi^2> (the paper at f* = 0.25)")
        .real("gamma_min", 1.7, "1", "lower end of the Gamma range fitted (the upper end is Gamma_c^LR)", Range::any());
    return p;
  }();
  return t;
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string c;
  while (std::getline(ss, c, ',')) out.push_back(c);
  return out;
}

// Rows of a CSV with a header, as name -> column (numbers; non-numeric cells become NaN). Empty lines and
// lines starting with '#' (comments, also before the header) are skipped.
std::map<std::string, std::vector<double>> read_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw core::Error("cannot read " + path);
  std::string line;
  while (std::getline(in, line) && (line.empty() || line[0] == '#')) {
  }
  const auto names = split_csv(line);
  std::map<std::string, std::vector<double>> cols;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto cells = split_csv(line);
    for (std::size_t i = 0; i < names.size(); ++i) {
      char* end = nullptr;
      const double v = i < cells.size() ? std::strtod(cells[i].c_str(), &end) : NAN;
      cols[names[i]].push_back(end && end != cells[i].c_str() ? v : NAN);
    }
  }
  return cols;
}

void append_data(MPI_Comm comm, const std::string& path, sh::Curve& d) {
  namespace fs = std::filesystem;
  if (fs::is_directory(path)) {
    std::vector<std::string> files;
    for (const auto& e : fs::directory_iterator(path))
      if (fs::exists(e.path() / "results.h5")) files.push_back((e.path() / "results.h5").string());
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      io::H5File h = io::H5File::open(comm, f, io::Mode::read);
      if (!h.exists("/summary")) continue;
      d.x.push_back(h.attr_double("/config", "gamma"));
      d.psi2.push_back(h.attr_double("/summary", "psi2_mean"));
      d.psi2_sem.push_back(h.has_attr("/summary", "psi2_sem") ? h.attr_double("/summary", "psi2_sem") : 0.0);
      d.pmax.push_back(h.attr_double("/summary", "pmax_mean"));
      d.pmax_sem.push_back(h.has_attr("/summary", "pmax_sem") ? h.attr_double("/summary", "pmax_sem") : 0.0);
    }
  } else if (fs::exists(path)) {
    auto c = read_csv(path);
    for (const char* need : {"gamma", "psi2", "pmax"})
      if (!c.count(need)) throw core::Error("option -fit_data = '" + path + "': no column '" + need + "'");
    const auto col = [&](const char* name) {
      return c.count(name) ? c[name] : std::vector<double>(c["gamma"].size(), 0.0);
    };
    for (auto [to, name] : {std::pair{&d.x, "gamma"},
                            {&d.psi2, "psi2"},
                            {&d.pmax, "pmax"},
                            {&d.psi2_sem, "psi2_sem"},
                            {&d.pmax_sem, "pmax_sem"}}) {
      const auto v = col(name);
      to->insert(to->end(), v.begin(), v.end());
    }
  } else {
    throw core::Error("option -fit_data: '" + path + "' is neither a directory nor a file");
  }
}

// -fit_data: one or several comma-separated CSV files or scan directories; runs at the same Gamma
// (other seeds) are merged into one point (sh::merge_repeats).
sh::Curve read_data(MPI_Comm comm, const std::string& paths) {
  sh::Curve d;
  std::stringstream ss(paths);
  for (std::string p; std::getline(ss, p, ',');)
    if (!p.empty()) append_data(comm, p, d);
  const std::size_t runs = d.x.size();
  d = sh::merge_repeats(d);
  if (d.x.size() < 4) throw core::Error("option -fit_data = '" + paths + "': fewer than 4 measured Gamma values");
  if (runs > d.x.size()) {
    int rank = 0;
    MPI_Comm_rank(comm, &rank);
    if (rank == 0)
      std::printf("shaker-fit: %zu runs at %zu Gamma values (repeats averaged; error = max(propagated, scatter))\n",
                  runs, d.x.size());
  }
  return d;
}

}  // namespace

static const char help[] = "shaker-fit: SH fit of measured pattern curves (docs/fit.md). Options: -help.\n";

int main(int argc, char** argv) {
  io::set_command_line(argc, argv);
  return core::run_main(argc, argv, help, [](MPI_Comm comm) {
    auto tabs = sh::tables();
    tabs.push_back(&fit_table());
    const core::Config cfg = core::read_config(comm, tabs);
    if (core::help_requested()) return 0;
    const std::vector<std::string> foreign = {"md_", "cont_"};
    core::reject_unknown_options(foreign);
    const sh::RunSettings base = sh::RunSettings::from_config(cfg);
    const pattern::Options popt = pattern::options_from(cfg);
    const core::RunControl rc = core::RunControl::from_config(cfg);
    if (cfg.text("fit_data").empty())
      throw core::Error("option -fit_data: give the measured curves (CSVs or scan directories, comma-separated)");
    const double fmin = cfg.real("fit_noise_min"), fmax = cfg.real("fit_noise_max");
    const double emin = cfg.real("fit_eps_min"), emax = cfg.real("fit_eps_max"), estep = cfg.real("fit_eps_step");
    if (!(fmax > fmin)) throw core::Error("options -fit_noise_min, -fit_noise_max: need min < max");
    if (!(emax > emin)) throw core::Error("options -fit_eps_min, -fit_eps_max: need min < max");
    const sh::Curve data = read_data(comm, cfg.text("fit_data"));
    // The measured onset first: a curve without one is refused before any SH run.
    const sh::Onset onset = sh::onset_from_name(cfg.text("fit_onset"));
    if (cfg.real("fit_gamma_lr") == 0) sh::measured_onset(data, onset);

    std::vector<double> noise;
    std::vector<sh::Curve> curves;
    if (!cfg.text("fit_sh_sweep").empty()) {
      auto c = read_csv(cfg.text("fit_sh_sweep"));
      for (const char* need : {"eps", "noise", "psi2_mean", "psi2_sem", "pmax_mean", "pmax_sem"})
        if (!c.count(need)) throw core::Error("option -fit_sh_sweep: no column '" + std::string(need) + "'");
      std::map<double, sh::Curve> by_f;
      for (std::size_t i = 0; i < c["eps"].size(); ++i) {
        sh::Curve& s = by_f[c["noise"][i]];
        s.x.push_back(c["eps"][i]);
        s.psi2.push_back(c["psi2_mean"][i]);
        s.psi2_sem.push_back(c["psi2_sem"][i]);
        s.pmax.push_back(c["pmax_mean"][i]);
        s.pmax_sem.push_back(c["pmax_sem"][i]);
      }
      for (auto& [f, s] : by_f) {
        s.sort();
        noise.push_back(f);
        curves.push_back(s);
      }
    } else {
      const int nf = int(cfg.integer("fit_noise_count"));
      for (int k = 0; k < nf; ++k) noise.push_back(fmin * std::pow(fmax / fmin, double(k) / (nf - 1)));
      std::vector<double> eps;
      for (int i = 0; emin + i * estep <= emax + 1e-9 * estep; ++i) eps.push_back(emin + i * estep);
      core::info(comm, "fit: %zu F values x %zu eps values x %lld repeats = %zu SH runs of %lld steps on %d ranks",
                 noise.size(), eps.size(), cfg.integer("fit_repeats"),
                 noise.size() * eps.size() * std::size_t(cfg.integer("fit_repeats")),
                 static_cast<long long>(base.total_steps()), core::comm_size(comm));
      curves = sh::run_sweeps(comm, base, popt, noise, eps, int(cfg.integer("fit_repeats")));
    }
    sh::FitSettings fs;
    fs.gamma_lr = cfg.real("fit_gamma_lr");
    fs.gamma_min = cfg.real("fit_gamma_min");
    fs.onset = onset;
    const sh::FitResult r = sh::fit(noise, curves, data, fs);

    core::create_output_dir(comm, rc.output);
    io::H5File h = io::H5File::create(comm, rc.output + "/fit.h5");
    io::write_provenance(h, "fit", cfg);
    h.create_group("/fit");
    h.set_attr("/fit", "noise", r.noise);
    h.set_attr("/fit", "noise_lo", r.noise_lo);
    h.set_attr("/fit", "noise_hi", r.noise_hi);
    h.set_attr("/fit", "bracketed", static_cast<long long>(r.bracketed));
    h.set_attr("/fit", "delta_eps", r.delta_eps);
    h.set_attr("/fit", "delta_eps_err", r.delta_eps_err);
    h.set_attr("/fit", "gamma_lr", r.gamma_lr);
    h.set_attr("/fit", "gamma_lr_err", r.gamma_lr_err);
    h.set_attr("/fit", "gamma_mf", r.gamma_mf);
    h.set_attr("/fit", "gamma_mf_err", r.gamma_mf_err);
    h.set_attr("/fit", "scale", r.scale);
    h.set_attr("/fit", "r2_min", r.r2_min);
    h.set_attr("/fit", "line", r.line());
    h.set_attr("/fit", "onset", std::string(sh::onset_name(fs.onset)));
    std::vector<double> rf, rr, rd, rs, rg;
    for (const auto& c : r.curve) {
      rf.push_back(c.noise);
      rr.push_back(c.r2);
      rd.push_back(c.delta_eps);
      rs.push_back(c.scale);
      rg.push_back(c.gamma_mf);
    }
    h.create_group("/r2");
    h.write_all<double>("/r2/noise", rf, {rf.size()});
    h.write_all<double>("/r2/r2", rr, {rr.size()});
    h.write_all<double>("/r2/delta_eps", rd, {rd.size()});
    h.write_all<double>("/r2/scale", rs, {rs.size()});
    h.write_all<double>("/r2/gamma_mf", rg, {rg.size()});
    h.create_group("/data");
    for (auto [name, v] : {std::pair{"gamma", &data.x},
                           {"psi2", &data.psi2},
                           {"psi2_sem", &data.psi2_sem},
                           {"pmax", &data.pmax},
                           {"pmax_sem", &data.pmax_sem}})
      h.write_all<double>(std::string("/data/") + name, *v, {v->size()});
    const std::vector<double> repeats(data.repeats.begin(), data.repeats.end());  // runs averaged per point
    h.write_all<double>("/data/repeats", repeats, {repeats.size()});
    for (std::size_t k = 0; k < curves.size(); ++k) {
      const std::string g = "/sh/" + std::to_string(k);
      h.create_group(g);
      h.set_attr(g, "noise", noise[k]);
      for (auto [name, v] : {std::pair{"eps", &curves[k].x},
                             {"psi2", &curves[k].psi2},
                             {"psi2_sem", &curves[k].psi2_sem},
                             {"pmax", &curves[k].pmax},
                             {"pmax_sem", &curves[k].pmax_sem}})
        h.write_all<double>(g + "/" + name, *v, {v->size()});
    }
    h.close();
    if (core::comm_rank(comm) == 0) {
      std::ofstream csv(rc.output + "/fit.csv");
      csv << "noise,r2,delta_eps,gamma_mf,scale,points\n";
      for (const auto& c : r.curve)
        csv << c.noise << "," << c.r2 << "," << c.delta_eps << "," << c.gamma_mf << "," << c.scale << "," << c.points
            << "\n";
    }
    core::info(comm, "%s", r.line().c_str());
    return 0;
  });
}
