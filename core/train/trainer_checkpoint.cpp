#include "core/train/trainer_checkpoint.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "core/io/atomic_file.h"
#include "core/model/torch_util.h"

namespace styleerd::train_parts {

namespace {

namespace fs = std::filesystem;

const char* kCsvHeader =
    "stage,epoch,seconds,windows_per_second,rec,quat,pos,vel,adv,per,cri,gp,score_real,"
    "score_fake,cls_loss,cls_accuracy,score_mismatch,score_mismatch_content,content_ce,"
    "content_acc,content_pose_ce,content_pose_acc,style_ce,style_acc,accel,jerk\n";

std::string csv_row(const EpochLog& e) {
  char buf[512];
  std::snprintf(
      buf, sizeof(buf),
      "%s,%d,%.2f,%.1f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.5f,%.5f,%.6f,%.4f,%.5f,%.5f,%.6f,"
      "%.4f,%.6f,%.4f,%.6f,%.4f,%.6f,%.6f\n",
      e.stage.c_str(), e.epoch, e.seconds, e.windows_per_second, e.rec, e.quat, e.pos, e.vel, e.adv,
      e.per, e.cri, e.gp, e.score_real, e.score_fake, e.cls_loss, e.cls_accuracy, e.score_mismatch,
      e.score_mismatch_content, e.content_ce, e.content_acc, e.content_pose_ce, e.content_pose_acc,
      e.style_ce, e.style_acc, e.accel, e.jerk);
  return buf;
}

// The reverse of read_state, into dir/state.txt; the pose-aware classifier's and D_S's counts
// only once they have been trained. Throws when the file cannot be written.
void write_state(const fs::path& dir, const CheckpointState& s) {
  std::ofstream st(dir / "state.txt");
  st << "classifier_epochs " << s.classifier_epochs_done << "\n"
     << "generator_epochs " << s.generator_epochs_done << "\n"
     << "generator_batches " << s.generator_batches_done << "\n";
  if (s.pose_classifier_epochs_done > 0) {
    st << "pose_classifier_epochs " << s.pose_classifier_epochs_done << "\n";
  }
  if (s.style_classifier_epochs_done > 0) {
    st << "style_classifier_epochs " << s.style_classifier_epochs_done << "\n";
  }
  if (!st) throw std::runtime_error("cannot write state.txt");
}

// The checkpoint's networks and optimizers, each with its file name: each(name, network or
// optimizer). The pose-aware classifier's and D_S's once trained; the average's (kEmaFile)
// aside, since a checkpoint may lack it.
template <typename Each>
void for_each_checkpoint_file(Networks& n, const CheckpointState& state, Each&& each) {
  each("generator.pt", n.generator);
  each("discriminator.pt", n.discriminator);
  each("classifier.pt", n.classifier);
  each("opt_generator.pt", *n.opt_g);
  each("opt_discriminator.pt", *n.opt_d);
  each("opt_classifier.pt", *n.opt_c);
  if (state.pose_classifier_epochs_done > 0) {
    each("pose_classifier.pt", n.pose_classifier);
    each("opt_pose_classifier.pt", *n.opt_p);
  }
  if (state.style_classifier_epochs_done > 0) {
    each("style_classifier.pt", n.style_classifier);
    each("opt_style_classifier.pt", *n.opt_s);
  }
}

constexpr const char* kEmaFile = "generator_ema.pt";

}  // namespace

Status upgrade_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Error{path + ": cannot read the loss log"};
  std::string header;
  std::getline(in, header);
  const std::string current(kCsvHeader, std::strlen(kCsvHeader) - 1);  // without '\n'
  if (header == current) return Status::Ok();
  if (current.rfind(header, 0) != 0) {
    return Error{path + ": the loss log's columns are not this trainer's (header '" + header +
                 "'); move it away or pick another --out"};
  }
  const auto count = [](const std::string& line) {
    return std::count(line.begin(), line.end(), ',');
  };
  const std::ptrdiff_t missing = count(current) - count(header);
  std::string padding;
  for (std::ptrdiff_t k = 0; k < missing; ++k) padding += ",0";
  std::string text = current + "\n";
  for (std::string line; std::getline(in, line);) {
    if (!line.empty()) text += line + padding + "\n";
  }
  in.close();
  return write_file_atomically(path, text);
}

Status append_csv(const std::string& path, const EpochLog& e) {
  const bool fresh = !fs::exists(path) || fs::file_size(path) == 0;
  std::ofstream out(path, std::ios::app);
  if (!out) return Error{path + ": cannot write the loss log"};
  if (fresh) out << kCsvHeader;
  out << csv_row(e);
  return out ? Status::Ok() : Status(Error{path + ": write failed"});
}

Result<CheckpointState> read_state(const std::string& dir) {
  std::ifstream in(fs::path(dir) / "state.txt");
  if (!in) return Error{dir + ": not a checkpoint (no state.txt)"};
  CheckpointState s;
  std::string key;
  int value = 0;
  while (in >> key >> value) {
    if (key == "classifier_epochs") s.classifier_epochs_done = value;
    if (key == "pose_classifier_epochs") s.pose_classifier_epochs_done = value;
    if (key == "style_classifier_epochs") s.style_classifier_epochs_done = value;
    if (key == "generator_epochs") s.generator_epochs_done = value;
    if (key == "generator_batches") s.generator_batches_done = value;
  }
  if (s.classifier_epochs_done < 0 || s.pose_classifier_epochs_done < 0 ||
      s.style_classifier_epochs_done < 0 || s.generator_epochs_done < 0 ||
      s.generator_batches_done < 0) {
    return Error{dir + "/state.txt: negative epoch or batch counts"};
  }
  return s;
}

Status build_fresh_networks(Networks& n, const ModelFile& metadata, const Tensors& t,
                            const TrainOptions& options) {
  return guard_torch("train", [&] {
    n.generator = StyleErd(metadata);
    DiscriminatorOptions d_opts;
    d_opts.input_dim = 6 * t.J;
    d_opts.window_frames = t.T;
    d_opts.num_styles = t.nS;
    d_opts.num_contents = t.nC;
    d_opts.attention = options.attention;
    n.discriminator = FTAttDiscriminator(d_opts);
    ContentClassifierOptions c_opts;
    c_opts.input_dim = 10 * t.J;
    c_opts.num_contents = t.nC;
    n.classifier = ContentClassifier(c_opts);

    n.opt_g = std::make_unique<torch::optim::Adam>(n.generator->parameters(),
                                                   torch::optim::AdamOptions(options.lr_generator));
    n.opt_d = std::make_unique<torch::optim::Adam>(
        n.discriminator->parameters(), torch::optim::AdamOptions(options.lr_discriminator));
    n.opt_c = std::make_unique<torch::optim::Adam>(
        n.classifier->parameters(), torch::optim::AdamOptions(options.lr_classifier));
  });
}

Status build_plain_classifier(ContentClassifier& net, std::unique_ptr<torch::optim::Adam>& opt,
                              const Tensors& t, int outputs, const TrainOptions& options) {
  return guard_torch("train", [&] {
    ContentClassifierOptions opts;
    opts.input_dim = 10 * t.J;
    opts.num_contents = outputs;
    opts.instance_norm = false;
    net = ContentClassifier(opts);
    opt = std::make_unique<torch::optim::Adam>(net->parameters(),
                                               torch::optim::AdamOptions(options.lr_classifier));
  });
}

Status restore_networks(Networks& n, const CheckpointState& state, const ModelFile& metadata,
                        const Tensors& t, const TrainOptions& options) {
  if (state.pose_classifier_epochs_done > 0) {
    Status made = build_plain_classifier(n.pose_classifier, n.opt_p, t, t.nC, options);
    if (!made) return made;
  }
  if (state.style_classifier_epochs_done > 0) {
    Status made = build_plain_classifier(n.style_classifier, n.opt_s, t, t.nS, options);
    if (!made) return made;
  }
  const fs::path dir = options.resume_dir;
  Status resumed = guard_torch(options.resume_dir, [&] {
    for_each_checkpoint_file(n, state, [&](const char* name, auto& saved) {
      torch::load(saved, (dir / name).string());
    });
  });
  if (!resumed) return resumed;
  if (options.ema_decay > 0.0 && fs::is_regular_file(dir / kEmaFile)) {
    Status ema_loaded = guard_torch(options.resume_dir, [&] {
      n.generator_ema = StyleErd(metadata);
      torch::load(n.generator_ema, (dir / kEmaFile).string());
    });
    if (!ema_loaded) return ema_loaded;
  }
  auto set_lr = [](torch::optim::Adam& opt, double lr) {
    for (auto& group : opt.param_groups()) {
      static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
    }
  };
  set_lr(*n.opt_g, options.lr_generator);
  set_lr(*n.opt_d, options.lr_discriminator);
  set_lr(*n.opt_c, options.lr_classifier);
  if (n.opt_p) set_lr(*n.opt_p, options.lr_classifier);
  if (n.opt_s) set_lr(*n.opt_s, options.lr_classifier);
  if (options.progress) {
    std::fprintf(stderr, "resumed %s: classifier %d epochs, generator %d epochs and %d batches\n",
                 options.resume_dir.c_str(), state.classifier_epochs_done,
                 state.generator_epochs_done, state.generator_batches_done);
  }
  return Status::Ok();
}

Status save_run(Networks& n, const CheckpointState& state, const ModelFile& metadata,
                const std::string& ckpt_dir, const TrainOptions& options) {
  const bool use_ema = static_cast<bool>(n.generator_ema);
  StyleErd& written_generator = use_ema ? n.generator_ema : n.generator;
  Status saved = save_model(metadata, written_generator, options.out_path);
  if (!saved) return saved;
  const fs::path tmp = ckpt_dir + ".tmp";
  std::error_code ec;
  fs::remove_all(tmp, ec);
  fs::create_directories(tmp, ec);
  if (ec) return Error{tmp.string() + ": " + ec.message()};
  Status kept = save_model(metadata, written_generator, (tmp / kCheckpointModel).string());
  if (!kept) return kept;
  Status written = guard_torch(ckpt_dir, [&] {
    for_each_checkpoint_file(n, state, [&](const char* name, const auto& kept_value) {
      torch::save(kept_value, (tmp / name).string());
    });
    if (use_ema) torch::save(n.generator_ema, (tmp / kEmaFile).string());
    write_state(tmp, state);
  });
  if (!written) return written;
  fs::remove_all(ckpt_dir, ec);
  fs::rename(tmp, ckpt_dir, ec);
  if (ec) return Error{ckpt_dir + ": " + ec.message()};
  return Status::Ok();
}

}  // namespace styleerd::train_parts
