// sinter-post: agglomeration measures (Wang & Chen 2012, Sect. 3) of a series of LIGGGHTS dumps.
#include "analysis.h"
#include "dump_vtk.h"
#include "format.h"
#include "parse_number.h"
#include "series.h"
#include "vtk_output.h"

#include <CLI/CLI.hpp>

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <new>
#include <optional>
#include <stdexcept>
#include <thread>
#include <vector>

namespace {

using sinter::VolumeMethod;
using Clock = std::chrono::steady_clock;

const char *const kDescription = R"(Agglomeration measures of a sintering DEM run (Wang & Chen 2012, Sect. 3).

DUMP files: LIGGGHTS `dump custom` text (one or many frames per file, gzip too; /dev/stdin) or
`dump custom/vtk` files (.vtk, .vtp, .vtu; the step is taken from the file name), given in step order.
Columns by name: id; xu yu zu, or x y z (unwrapped with ix iy iz along periodic axes), or the scaled
xsu ysu zsu or xs ys zs (fractions of the box edges); radius or diameter; type (optional, read from
the first frame for the --vtk fields; other columns are skipped).
Frames without particles before the first with some, and a frame repeating the step of the one before
it, are skipped with a note on standard error.

The first frame is the reference. CSV columns (one row per frame):
  step,time,n,densification,variance,theta_mean_deg,coordination_mean
  time               step * --dt (empty without --dt)
  n                  particles analysed (present in the first frame and in this one)
  densification      (D - D0)/D0 = V0/V - 1; V from --volume:
                       gyration  V ~ sqrt(det G), G the gyration tensor of the centres (free compact)
                       hull      volume of the convex hull of the centres (free compact)
                       box       volume of the simulation box (periodic compact)
                     default: box if the first frame's box is periodic along x, y and z, else gyration
  variance           population variance of the distances of the neighbour pairs fixed in the first
                     frame (r_ij < cutoff * mean radius), the distances in units of the first frame's
                     mean radius, the variance in its square (dump length units with --raw-variance)
  theta_mean_deg     mean angle between each displacement since the first frame and the vector from the
                     initial position to the initial centroid; over particles that moved more than 1e-6
                     mean radii and are not at the centroid (empty when none)
  coordination_mean  mean number of overlapping neighbours, r_ij < R_i + R_j
Undefined values are empty fields. Without --csv and --vtk the CSV goes to standard output.)";

struct Timing {
  double read = 0, reference = 0, csv = 0, vtk = 0;
  sinter::StepTimes steps;

  // The rows of the --timing table.
  std::vector<std::pair<const char *, double>> rows() const {
    const sinter::StepTimes &s = steps;
    return {{"read+parse", read},
            {"reference pairs", reference},
            {"map ids", s.ids},
            {"volume", s.volume},
            {"variance", s.variance},
            {"theta", s.theta},
            {"coordination", s.coordination},
            {"particle fields", s.fields},
            {"analysis (sum of steps)", s.ids + s.volume + s.variance + s.theta + s.coordination + s.fields},
            {"vtk output", vtk},
            {"csv output", csv}};
  }
};

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Seconds of the first frame (which also sets up the reference and the first contact search) and the
// mean of the later ones.
void print_timing(const Timing &first, const Timing &total, std::size_t frames, std::size_t particles) {
  std::fprintf(stderr, "timing: %zu frames, %zu particles in the first frame; seconds\n", frames, particles);
  std::fprintf(stderr, "  %-24s %12s %20s\n", "step", "first frame", "later frames (mean)");
  const auto a = first.rows(), b = total.rows();
  for (std::size_t k = 0; k < a.size(); ++k) {
    std::fprintf(stderr, "  %-24s %12.4f", a[k].first, a[k].second);
    if (frames > 1)
      std::fprintf(stderr, " %20.4f\n", (b[k].second - a[k].second) / static_cast<double>(frames - 1));
    else
      std::fprintf(stderr, " %20s\n", "-");
  }
}

// "\r"-updated status line, at most a few times per second, only on a terminal.
class Progress {
public:
  Progress() : enabled_(isatty(STDERR_FILENO) == 1) {}
  void update(std::size_t frames, const sinter::Frame &frame) {
    if (!enabled_ || seconds_since(last_) < 0.25)
      return;
    last_ = Clock::now();
    std::fprintf(stderr, "\rsinter-post: frame %zu, step %lld, %s\033[K", frames,
                 static_cast<long long>(frame.step), frame.source.c_str());
  }
  // Erases the status line (before other output on standard error).
  void clear() {
    if (enabled_)
      std::fprintf(stderr, "\r\033[K");
  }
  ~Progress() { clear(); }

private:
  bool enabled_;
  Clock::time_point last_{}; // long ago: the first frame is shown at once
};

// Option values are read as text, checked by these validators (whose messages name the value and what is
// accepted; CLI11 puts the option's name before them), then converted by the same parsers.
CLI::Validator number_in_range() {
  return CLI::Validator(
      [](const std::string &text) {
        double value = 0;
        // From 1e-300: a subnormal --dt loses digits in every time (1e-320 gave 9.99989e-318).
        constexpr const char *kAccepted = " (accepted: a number from 1e-300 to 1e300)";
        if (!sinter::parse_double(text, value))
          return "'" + text + "' is not a number" + kAccepted;
        return value >= 1e-300 && value <= 1e300 ? std::string()
                                                 : "'" + text + "' is out of range" + kAccepted;
      },
      "");
}
constexpr long long kMaxThreads = 1024;
CLI::Validator thread_count() {
  return CLI::Validator(
      [](const std::string &text) {
        long long value = 0;
        return sinter::parse_integer(text, value) && value > 0 && value <= kMaxThreads
                   ? std::string()
                   : "'" + text + "' is not a whole number from 1 to " + std::to_string(kMaxThreads);
      },
      "");
}

const std::vector<std::pair<std::string, VolumeMethod>> kVolumeMethods{
    {"gyration", VolumeMethod::Gyration}, {"hull", VolumeMethod::Hull}, {"box", VolumeMethod::Box}};

std::optional<VolumeMethod> volume_method_named(const std::string &name) {
  for (const auto &[known, method] : kVolumeMethods)
    if (known == name)
      return method;
  return std::nullopt;
}

CLI::Validator volume_method() {
  return CLI::Validator(
      [](const std::string &text) {
        if (volume_method_named(text))
          return std::string();
        std::string accepted;
        for (const auto &entry : kVolumeMethods)
          accepted += (accepted.empty() ? "" : ", ") + entry.first;
        return "'" + text + "' is not a volume method (accepted: " + accepted + ")";
      },
      "");
}

double number_of(const std::string &checked_text) {
  double value = 0;
  sinter::parse_double(checked_text, value);
  return value;
}
unsigned thread_count_of(const std::string &checked_text) {
  long long value = 0;
  sinter::parse_integer(checked_text, value);
  return static_cast<unsigned>(value);
}

// "1 frame", "2 frames".
std::string frames_text(std::size_t count) {
  return std::to_string(count) + (count == 1 ? " frame" : " frames");
}

// "OUTPUT: cannot write: REASON", the reason from errno (left by the failed open or write) if set.
std::string cannot_write_csv(const std::string &output) {
  return output + ": cannot write" + (errno != 0 ? std::string(": ") + std::strerror(errno) : "");
}

// Outputs that would overwrite a DUMP file (read from memory while the output is written) or one
// another: a message naming them, or empty. Paths that do not exist yet are compared as written.
std::string overwritten_input(const std::vector<std::string> &dumps, const std::string &csv_path,
                              const std::string &vtk_dir) {
  namespace fs = std::filesystem;
  // "d/" names the directory "d" too.
  const auto normal = [](const fs::path &p) {
    const fs::path normal = p.lexically_normal();
    return normal.has_filename() || !normal.has_parent_path() ? normal : normal.parent_path();
  };
  const auto same = [&](const fs::path &a, const fs::path &b) {
    std::error_code error;
    const bool equivalent = fs::equivalent(a, b, error);
    return error ? fs::weakly_canonical(normal(a), error) == fs::weakly_canonical(normal(b), error)
                 : equivalent;
  };
  const auto directory_of = [](const fs::path &p) {
    return p.has_parent_path() ? p.parent_path() : fs::path(".");
  };
  const bool csv_file = !csv_path.empty() && csv_path != "-";
  for (const std::string &dump : dumps) {
    if (csv_file && same(csv_path, dump))
      return "--csv: '" + csv_path + "' is the DUMP file '" + dump + "', which it would overwrite";
    if (!vtk_dir.empty() && sinter::vtk_output_name(fs::path(dump).filename().string()) &&
        same(directory_of(dump), vtk_dir))
      return "--vtk: '" + vtk_dir + "' holds the DUMP file '" + dump + "', which the output would overwrite";
  }
  if (csv_file && !vtk_dir.empty() && sinter::vtk_output_name(fs::path(csv_path).filename().string()) &&
      same(directory_of(csv_path), vtk_dir))
    return "--csv: '" + csv_path + "' is a file that --vtk '" + vtk_dir + "' writes";
  if (csv_file && !vtk_dir.empty() && same(csv_path, vtk_dir))
    return "--csv: '" + csv_path + "' is the directory that --vtk '" + vtk_dir + "' writes into";
  return {};
}

int run(int argc, char **argv) {
  CLI::App app(kDescription, "sinter-post");
  std::vector<std::string> dumps;
  std::string csv_path, vtk_dir;
  std::optional<double> dt;
  std::optional<VolumeMethod> volume;
  sinter::AnalysisOptions options;
  bool timing = false;
  options.threads = std::max(1u, std::thread::hardware_concurrency());
  // Required, but checked after the parse: an unknown option (a DUMP named "-x.dump", which needs "--"
  // or "./") is then named as such rather than reported as a missing DUMP.
  app.add_option("DUMP", dumps, "dump files in step order (/dev/stdin for standard input)");
  app.add_option("--csv", csv_path, "write the per-frame CSV to FILE ('-': standard output)")
      ->type_name("FILE");
  app.add_option("--vtk", vtk_dir, "write DIR/sinter_STEP.vtp per frame and DIR/sinter.pvd")
      ->type_name("DIR");
  std::string dt_text, volume_name, cutoff_text, threads_text;
  app.add_option("--dt", dt_text, "time step in seconds: time = step * dt")
      ->check(number_in_range())
      ->type_name("SECONDS");
  app.add_option("--volume", volume_name, "how V is measured: gyration, hull or box (default: see above)")
      ->check(volume_method())
      ->type_name("METHOD");
  app.add_option("--cutoff", cutoff_text, "neighbour cutoff in mean radii (default 3)")
      ->check(number_in_range())
      ->type_name("FACTOR");
  app.add_flag("--raw-variance", options.raw_variance, "variance of distances in dump length units");
  app.add_flag("--intersect", options.intersect,
               "drop ids missing from a frame or new in it instead of stopping");
  app.add_flag("--remove-rotation", options.remove_rotation,
               "theta of the displacements left after removing the compact's best rigid motion (its "
               "centroid's translation and rotation; free compacts only)");
  app.add_flag("--timing", timing,
               "print the seconds of each step (first frame, later frames) to standard error");
  app.add_option("--threads", threads_text,
                 "threads for parsing, the neighbour search and the measures (default: cores)")
      ->check(thread_count())
      ->type_name("N");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError &e) {
    // CLI11 prints the message (--help: the help); a bad command line exits with status 2.
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (dumps.empty()) {
    std::cerr << "DUMP is required\nRun with --help for more information.\n";
    return 2;
  }
  if (const std::string clash = overwritten_input(dumps, csv_path, vtk_dir); !clash.empty()) {
    std::cerr << clash << "\nRun with --help for more information.\n";
    return 2;
  }
  if (!dt_text.empty())
    dt = number_of(dt_text);
  if (!cutoff_text.empty())
    options.cutoff_factor = number_of(cutoff_text);
  if (!threads_text.empty())
    options.threads = thread_count_of(threads_text);
  volume = volume_method_named(volume_name);

  const auto start_read = Clock::now();
  sinter::FrameSeries series(dumps, options.threads);
  // Types go into the VTK fields, from the first frame only: the text of later frames' types is skipped.
  series.read_types(!vtk_dir.empty());
  sinter::Frame frame;
  Timing t, first_frame;
  if (!series.next(frame)) // every file gives a frame or an error
    throw std::logic_error("the series gave no frame and no error");
  // LIGGGHTS dumps the steps before the particles are inserted too: the reference is the first frame
  // with particles.
  std::size_t empty_frames = 0;
  for (; frame.size() == 0; ++empty_frames)
    if (!series.next(frame))
      throw sinter::InputError(dumps.front() + ": no frame has particles");
  if (empty_frames > 0)
    std::fprintf(stderr, "sinter-post: %s without particles skipped; the reference is %s: step %lld\n",
                 frames_text(empty_frames).c_str(), frame.source.c_str(), static_cast<long long>(frame.step));
  series.read_types(false);
  t.read += seconds_since(start_read);

  options.volume =
      volume.value_or(frame.box && frame.box->all_periodic() ? VolumeMethod::Box : VolumeMethod::Gyration);
  std::ofstream csv_file;
  const bool csv_to_stdout = csv_path == "-" || (csv_path.empty() && vtk_dir.empty());
  const bool csv_wanted = csv_to_stdout || !csv_path.empty();
  const std::string csv_name = csv_to_stdout ? "standard output" : "--csv " + csv_path;
  std::ostream *csv = nullptr; // set by open_csv, at the first row
  // Each row is checked as it is written (errno then tells why): a failed stream writes nothing more.
  const auto write_csv = [&](const auto &write) {
    errno = 0;
    write(*csv);
    if (!*csv)
      throw sinter::InputError(cannot_write_csv(csv_name));
  };
  // The CSV is opened (an earlier file truncated) and its header written with the first row, so that an
  // error of the first frame found by its analysis (a duplicate id, a box too narrow for the cutoff, an
  // option the frame does not allow) leaves an earlier file as it was.
  const auto open_csv = [&] {
    if (!csv_to_stdout) {
      errno = 0;
      csv_file.open(csv_path);
      if (!csv_file)
        throw sinter::InputError(cannot_write_csv(csv_name));
    }
    csv = csv_to_stdout ? &std::cout : &csv_file;
    write_csv([](std::ostream &out) {
      out << "step,time,n,densification,variance,theta_mean_deg,coordination_mean\n";
    });
  };
  // The .vtp files are written while the next frame is read and analysed, but for VTK inputs.
  std::optional<sinter::VtkSeriesWriter> vtk;
  if (!vtk_dir.empty())
    vtk.emplace(vtk_dir);
  const bool vtk_inputs = std::any_of(dumps.begin(), dumps.end(),
                                      [](const std::string &path) { return sinter::is_vtk_file(path); });
  options.particle_fields = vtk.has_value();

  const auto start_reference = Clock::now();
  sinter::Analysis analysis(frame, options);
  t.reference = seconds_since(start_reference);
  const std::size_t particles = frame.size();

  sinter::ParticleFields fields;
  Progress progress;
  std::size_t frames = 0;
  bool more = true;
  try {
    while (more) {
      sinter::ParticleFields *const frame_fields = vtk ? &fields : nullptr;
      const sinter::FrameMetrics m = frames == 0 ? analysis.analyse_first(frame, frame_fields, t.steps)
                                                 : analysis.analyse(frame, frame_fields, t.steps);
      ++frames;
      // To 15 digits: the product's last-bit error would show in the shortest text of the double.
      const double time = dt ? sinter::round_to_significant(static_cast<double>(m.step) * *dt, 15)
                             : std::numeric_limits<double>::quiet_NaN();
      if (dt && !std::isfinite(time))
        throw sinter::InputError(sinter::step_at(frame) + ": time = step * --dt " + dt_text +
                                 " is beyond the largest number (1.8e308): choose a smaller --dt");
      if (csv_wanted) {
        const auto start = Clock::now();
        if (!csv)
          open_csv();
        write_csv([&](std::ostream &out) {
          out << m.step << ',' << sinter::format_number(time) << ',' << m.n << ','
              << sinter::format_number(m.densification) << ',' << sinter::format_number(m.variance) << ','
              << sinter::format_number(m.theta_mean_deg) << ',' << sinter::format_number(m.coordination_mean)
              << '\n';
        });
        t.csv += seconds_since(start);
      }
      if (vtk) {
        const auto start = Clock::now();
        vtk->write(m.step, dt ? time : static_cast<double>(m.step), fields);
        if (vtk_inputs) // VTK is not used on two threads at once
          vtk->wait();
        t.vtk += seconds_since(start);
      }
      progress.update(frames, frame);
      if (frames == 1)
        first_frame = t;
      const auto start = Clock::now();
      more = series.next(frame);
      t.read += seconds_since(start);
    }
  } catch (...) {
    // An error of a frame waits for the .vtp of the frame before: if that could not be written, its error
    // comes first, as the frames do.
    if (vtk)
      vtk->wait();
    throw;
  }
  progress.clear();
  if (series.repeated_steps() > 0)
    std::fprintf(stderr, "sinter-post: %s skipped for repeating the step before (the first: %s)\n",
                 frames_text(series.repeated_steps()).c_str(), series.first_repeated().c_str());
  if (vtk) {
    const std::vector<std::string> others = vtk->finish();
    if (!others.empty())
      std::fprintf(
          stderr,
          "sinter-post: note: %s also holds %zu sinter_STEP.vtp file%s that this run did not write, of an "
          "earlier run perhaps (%s%s): sinter.pvd lists this run's frames only; remove %s before opening the "
          "group sinter_*.vtp in ParaView\n",
          vtk_dir.c_str(), others.size(), others.size() == 1 ? "" : "s", others.front().c_str(),
          others.size() > 1 ? " ..." : "", others.size() == 1 ? "it" : "them");
  }
  if (csv)
    write_csv([](std::ostream &out) { out.flush(); });
  if (timing)
    print_timing(first_frame, t, frames, particles);
  return 0;
}

} // namespace

int main(int argc, char **argv) {
  try {
    return run(argc, argv);
  } catch (const sinter::InputError &e) {
    std::cerr << e.what() << '\n';
  } catch (const std::bad_alloc &) {
    std::cerr
        << "sinter-post: out of memory: the frames and their neighbour pairs need more than there is (a "
           "smaller --cutoff finds fewer pairs)\n";
  } catch (const std::exception &e) {
    std::cerr << "sinter-post: " << e.what() << '\n';
  }
  return 1;
}
