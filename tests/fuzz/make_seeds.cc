// rbslam_fuzz_seeds OUT_DIR SOURCE_DIR: writes the seed corpus of every fuzz target into
// OUT_DIR/<target>/ (small valid inputs of each format, made here or taken from the small text
// fixtures under SOURCE_DIR/tests/*/data; nothing big is copied). Run by scripts/fuzz.sh.
#include <sys/stat.h>
#include <zlib.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "image_fixtures.h"  // tests/port_file: PNG / JPEG / PNM encoders
#include "test_files.h"      // tests/port_file: CARMEN lines

namespace {

using rbslam::test::Bytes;

std::string g_out;
int g_written = 0;

void MakeDir(const std::string& d) { ::mkdir(d.c_str(), 0755); }

void Seed(const char* target, const std::string& name, const std::string& bytes) {
  const std::string dir = g_out + "/" + target;
  MakeDir(dir);
  std::FILE* f = std::fopen((dir + "/" + name).c_str(), "wb");
  if (f == nullptr) return;
  std::fwrite(bytes.data(), 1, bytes.size(), f);
  std::fclose(f);
  ++g_written;
}
void Seed(const char* target, const std::string& name, const Bytes& bytes) {
  Seed(target, name, std::string(bytes.begin(), bytes.end()));
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// gzip of `text` in memory (deflate with a gzip header).
std::string Gzip(const std::string& text) {
  z_stream z{};
  deflateInit2(&z, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY);
  std::string out(deflateBound(&z, text.size()) + 32, '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(text.data()));
  z.avail_in = static_cast<uInt>(text.size());
  z.next_out = reinterpret_cast<Bytef*>(&out[0]);
  z.avail_out = static_cast<uInt>(out.size());
  deflate(&z, Z_FINISH);
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

std::string BreezyLine(long long ts, long long left, long long right, int beams) {
  std::string s = std::to_string(ts) + " 14554 " + std::to_string(left) + " " +
                  std::to_string(right);
  for (int i = 4; i < 24; ++i) s += (i == 7) ? " 167.2" : " 0";
  for (int i = 0; i < beams; ++i) s += " " + std::to_string(i % 7 == 0 ? 0 : 900 + 3 * i);
  return s + " 0\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: rbslam_fuzz_seeds OUT_DIR SOURCE_DIR\n");
    return 2;
  }
  g_out = argv[1];
  const std::string src = argv[2];
  MakeDir(g_out);
  using rbslam::test::Flaser;
  using rbslam::test::Odom;

  // CARMEN: FLASER / ODOM / ROBOTLASER1, comments and other records.
  const std::string carmen =
      "# CARMEN log\nPARAM robot_width 0.5\n" + Odom(0, 0, 0, 1.0) + "\n" +
      Flaser(5, 2.5, 0, 0, 0, 1.1) + "\n" + Odom(0.1, 0.02, 0.05, 1.2) + "\n" +
      Flaser(5, 2.4, 0.1, 0.02, 0.05, 1.3) + "\n" +
      "ROBOTLASER1 0 -1.5708 3.14159 0.0174533 81.9 0.01 0 4 1 2 3 4 0 "
      "10 20 0.1 9.5 19.5 0.2 0 0 0.5 0.5 0 101.5 host 101.75\n";
  Seed("carmen", "log", carmen);
  Seed("carmen", "one_laser", Flaser(3, 1.0, 1, 2, 0.3) + "\n");
  // BreezySLAM: first byte '0' 682 beams, '1' 1, '2' 3, '3' 8 (see fuzz_breezy.cc).
  Seed("breezy", "682", "0" + BreezyLine(1000000, 0, 0, 682) + BreezyLine(1100000, -100, 100, 682));
  Seed("breezy", "1", "1" + BreezyLine(1, 10, 20, 1) + BreezyLine(2, 30, 10, 1));
  Seed("breezy", "3", "2" + BreezyLine(5, 0, 0, 3) + BreezyLine(6, 1000, 990, 3));
  Seed("breezy", "8", "3" + BreezyLine(5, 0, 0, 8) + BreezyLine(7, -5, 5, 8));
  // Matches and ground truth: the small text fixtures in the tree.
  const char* matches[] = {"two_view_good", "two_view_bad_nan", "two_view_bad_parse",
                           "two_view_bad_trailing", "two_view_too_few", "two_view_too_many",
                           "two_view_all_outliers", "two_view_distorted"};
  for (const char* m : matches) {
    const std::string text = ReadFile(src + "/tests/mono/data/" + m + ".txt");
    if (text.empty()) continue;
    Seed("matches", m, text);
    Seed("line_reader_plain", m, text);
    Seed("line_reader_gzip", m, "0" + text);
  }
  const char* trajectories[] = {"gt_circle", "line_gt", "two_poses", "est_sim3", "bad_nan",
                                "bad_quaternion", "bad_order", "bad_row"};
  for (const char* t : trajectories) {
    const std::string text = ReadFile(src + "/tests/mono_eval/data/" + t + ".txt");
    if (text.size() > 8192 || text.empty()) continue;  // small ones only
    Seed("ground_truth", std::string("tum_") + t, "0" + text);
  }
  for (const char* l : {"landmarks_cov", "bad_landmarks"}) {
    const std::string text = ReadFile(src + "/tests/mono_eval/data/" + l + ".txt");
    if (!text.empty()) Seed("landmarks", l, text);
  }
  Seed("landmarks", "three", std::string("# x y z\n1 2 3\n\n-0.5 0.25 4e2\n"));
  Seed("ground_truth", "euroc",
       "1#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], "
       "q_RS_z []\n1403636580838555648,4.688319,-1.786938,0.783338,1,0,0,0,-0.027876\n"
       "1403636580843555328,4.688177,-1.786770,0.787350,0.7071068,0,0,0.7071068\n");
  Seed("ground_truth", "tsukuba",
       "2-0.000000 0.000000 0.000000 1.000000 0.000000 0.000000 0.000000 1.000000 0.000000 "
       "0.000000 0.000000 1.000000\n0.5 -0.2 1.0 0.999848 -0.017452 0 0.017452 0.999848 0 0 0 1\n");
  Seed("euroc", "imu",
       "1#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
       "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n"
       "1403636579758555392,-0.0991347,0.1403244,0.0289675,8.1476917,-0.3759215,-2.4026292\n"
       "1403636579763555584,-0.0991347,0.1396263,0.0282694,8.0332807,-0.4086104,-2.4026292\n");
  Seed("euroc", "sensor_yaml",
       "0# General sensor definitions.\nsensor_type: camera\ncomment: VI-Sensor cam0\n\n"
       "T_BS:\n  cols: 4\n  rows: 4\n  data: [0.0, -1.0, 0.0, -0.02,\n"
       "         1.0, 0.0, 0.0, -0.06,\n         0.0, 0.0, 1.0, 0.01,\n"
       "         0.0, 0.0, 0.0, 1.0]\n\nrate_hz: 20\nresolution: [8, 6]\n"
       "camera_model: pinhole\nintrinsics: [458.654, 457.296, 367.215, 248.375]\n"
       "distortion_model: radial-tangential\n"
       "distortion_coefficients: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]\n");
  // Line reader: CR/LF, blank, unterminated, gzip of those (first byte even: gzipped by the
  // target; odd: the raw bytes after the gzip magic, here a real deflate stream).
  Seed("line_reader_plain", "crlf", std::string("a\r\nbb\n\n  \nlast"));
  Seed("line_reader_plain", "gzip", Gzip(carmen));
  Seed("line_reader_gzip", "crlf", std::string("0a\r\nbb\n\nlast"));
  Seed("line_reader_gzip", "raw_stream", "1" + Gzip(carmen).substr(2));
  // Images: small PNG of several colour types, JPEG baseline / progressive, PGM / PPM / ASCII.
  using namespace rbslam::test;
  Seed("png", "grey8", EncodePng(Pattern(9, 7, 1), 9, 7, PNG_COLOR_TYPE_GRAY, 8));
  Seed("png", "rgb8", EncodePng(Pattern(8, 6, 3), 8, 6, PNG_COLOR_TYPE_RGB, 8));
  Seed("png", "grey8_interlaced", EncodePng(Pattern(9, 7, 1), 9, 7, PNG_COLOR_TYPE_GRAY, 8, true));
  Seed("png", "grey16", EncodePng(Pattern(4, 4, 2), 4, 4, PNG_COLOR_TYPE_GRAY, 16));
  Seed("png", "palette", EncodePng(Bytes{0, 1, 2, 1, 0, 1, 2, 1, 0}, 3, 3, PNG_COLOR_TYPE_PALETTE, 8,
                                   false, Bytes{0, 0, 0, 128, 128, 128, 255, 0, 0}));
  Seed("jpeg", "grey", EncodeJpeg(Smooth(16, 16, 1), 16, 16, 1, 90));
  Seed("jpeg", "rgb", EncodeJpeg(Smooth(24, 16, 3), 24, 16, 3, 80));
  Seed("jpeg", "progressive", EncodeJpeg(Smooth(16, 8, 3), 16, 8, 3, 75, true));
  Seed("pnm", "p5", EncodePnm(Pattern(5, 4, 1), 5, 4, 1));
  Seed("pnm", "p6", EncodePnm(Pattern(4, 3, 3), 4, 3, 3));
  Seed("pnm", "p2", std::string("P2\n# ascii\n3 2\n65535\n0 1000 65535\n7 8 9\n"));
  Seed("pnm", "p3", std::string("P3\n2 2\n15\n1 2 3 4 5 6 7 8 9 10 11 12\n"));
  std::printf("rbslam_fuzz_seeds: %d seed files in %s\n", g_written, g_out.c_str());
  return g_written > 0 ? 0 : 1;
}
