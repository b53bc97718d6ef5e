// File output of core/: HDF5 hand-off files (round trip, temporary name until close, bad input),
// CSV time series (flush and resume on restart), VTK PolyData read back by VTK itself, and
// ParaView collections.
#include <gtest/gtest.h>
#include <vtkDataArray.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLPolyDataReader.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "tests/unit/test_support.h"
#include "core/error.h"
#include "core/files.h"
#include "core/hdf5_file.h"
#include "core/time_series.h"
#include "core/vtk_writer.h"

using namespace geohazard::core;
namespace fs = std::filesystem;

namespace {

std::string test_dir() {
  const auto* info = testing::UnitTest::GetInstance()->current_test_info();
  const std::string dir =
      testing::TempDir() + "/io_test/" + info->test_suite_name() + "." + info->name();
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

using geohazard::testing_support::input_error_message;

}  // namespace

// ---------------------------------------------------------------------------------------------
// HDF5

TEST(Hdf5, RoundTripIsBitExact) {
  const std::string path = test_dir() + "/state.h5";
  const std::vector<double> reals = {1.0 / 3.0,
                                     -0.0,
                                     1e-300,
                                     -1e300,
                                     std::numeric_limits<double>::denorm_min(),
                                     std::numeric_limits<double>::infinity()};
  const std::vector<std::int32_t> ints = {std::numeric_limits<std::int32_t>::min(), -1, 0,
                                          std::numeric_limits<std::int32_t>::max()};
  const std::vector<std::uint8_t> bytes = {0, 1, 127, 255};
  const std::int64_t big = (std::int64_t(1) << 40) + 3;  // does not fit 32 bits
  {
    Hdf5Writer w(path);
    w.write("position", reals);
    w.write("id", ints);
    w.write("kind", bytes);
    w.write("none", std::vector<double>{});  // e.g. no removed particle
    w.attribute("time", 0.1 + 0.2);
    w.attribute("step", big);
    w.attribute("scene", std::string("dam-break, 2D"));
    w.close();
  }
  Hdf5Reader r(path);
  EXPECT_TRUE(r.has("position"));
  EXPECT_FALSE(r.has("velocity"));
  const auto reals_back = r.read_real("position");
  ASSERT_EQ(reals_back.size(), reals.size());
  for (std::size_t i = 0; i < reals.size(); ++i) {
    EXPECT_EQ(reals_back[i], reals[i]) << i;
    EXPECT_EQ(std::signbit(reals_back[i]), std::signbit(reals[i])) << i;  // -0 stays -0
  }
  EXPECT_EQ(r.read_int("id"), ints);
  EXPECT_EQ(r.read_byte("kind"), bytes);
  EXPECT_TRUE(r.has("none"));
  EXPECT_TRUE(r.read_real("none").empty());
  EXPECT_EQ(r.real_attribute("time"), 0.1 + 0.2);
  EXPECT_EQ(r.int_attribute("step"), big);
  EXPECT_EQ(r.text_attribute("scene"), "dam-break, 2D");
}

TEST(Hdf5, MissingDatasetOrAttributeIsAnInputErrorNamingIt) {
  const std::string path = test_dir() + "/state.h5";
  {
    Hdf5Writer w(path);
    w.write("mass", std::vector<double>{1, 2});
    w.close();
  }
  Hdf5Reader r(path);
  for (const auto& m : {input_error_message([&] { r.read_real("density"); }),
                        input_error_message([&] { r.real_attribute("density"); }),
                        input_error_message([&] { r.text_attribute("density"); })}) {
    EXPECT_NE(m.find(path), std::string::npos) << m;
    EXPECT_NE(m.find("density"), std::string::npos) << m;
  }
}

TEST(Hdf5, WritingADatasetTwiceIsAnError) {
  Hdf5Writer w(test_dir() + "/twice.h5");
  w.write("mass", std::vector<double>{1});
  EXPECT_THROW(w.write("mass", std::vector<double>{2}), std::runtime_error);
}

TEST(Hdf5, FileAppearsUnderItsNameOnlyAtClose) {
  const std::string path = test_dir() + "/checkpoint.h5";
  {
    Hdf5Writer w(path);
    w.write("mass", std::vector<double>{1, 2, 3});
    EXPECT_FALSE(fs::exists(path)) << "visible under the final name before close()";
    EXPECT_TRUE(fs::exists(temporary_name(path)));
    w.close();
    EXPECT_TRUE(fs::exists(path));
    EXPECT_FALSE(fs::exists(temporary_name(path)));
    w.close();  // a second close does nothing
  }
  // A writer that is destroyed without close() (a failed write) never replaces the good file.
  {
    Hdf5Writer w(path);
    w.write("mass", std::vector<double>{9});
  }
  EXPECT_EQ(Hdf5Reader(path).read_real("mass"), (std::vector<double>{1, 2, 3}));
  EXPECT_FALSE(fs::exists(temporary_name(path))) << "a failed write left its temporary behind";
}

TEST(Hdf5, ACorruptedDatasetFailsItsChecksumWithAMessageNamingIt) {
  const std::string path = test_dir() + "/checkpoint.h5";
  // A pattern that occurs once in the file: the dataset's raw data.
  std::vector<double> values(4096);
  for (std::size_t i = 0; i < values.size(); ++i) values[i] = 1234.5678 + 1e-3 * double(i);
  {
    Hdf5Writer w(path);
    w.write("position", values);
    w.write("mass", std::vector<double>(100, 0.25));
    w.close();
  }
  ASSERT_EQ(Hdf5Reader(path).read_real("position"), values);
  // Flip one bit in the middle of the data, as a bad disk block would.
  std::string bytes = read_text(path);
  const double probe = values[2000];
  const std::string pattern(reinterpret_cast<const char*>(&probe), sizeof probe);
  const auto at = bytes.find(pattern);
  ASSERT_NE(at, std::string::npos);
  bytes[at + 3] = static_cast<char>(bytes[at + 3] ^ 0x10);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  const std::string m = input_error_message([&] { Hdf5Reader(path).read_real("position"); });
  EXPECT_NE(m.find(path), std::string::npos) << m;
  EXPECT_NE(m.find("position"), std::string::npos) << m;
  EXPECT_NE(m.find("checksum"), std::string::npos) << m;
  // The other dataset is intact and still reads.
  EXPECT_EQ(Hdf5Reader(path).read_real("mass"), std::vector<double>(100, 0.25));
}

TEST(Hdf5, ReaderRejectsFilesThatAreNotHdf5) {
  const std::string dir = test_dir();
  const std::string text = dir + "/not.h5";
  std::ofstream(text) << "this is a text file, not HDF5\n";
  const std::string m1 = input_error_message([&] { Hdf5Reader r(text); });
  EXPECT_NE(m1.find(text), std::string::npos) << m1;
  const std::string missing = dir + "/missing.h5";
  const std::string m2 = input_error_message([&] { Hdf5Reader r(missing); });
  EXPECT_NE(m2.find(missing), std::string::npos) << m2;
  const std::string empty = dir + "/empty.h5";
  std::ofstream(empty).close();
  EXPECT_THROW(Hdf5Reader r(empty), InputError);
}

// ---------------------------------------------------------------------------------------------
// Time series

TEST(TimeSeries, FlushAndResumeKeepRowsUpToTheTime) {
  const std::string path = test_dir() + "/summary.csv";
  TimeSeries s(path, {"time [s]", "energy [J]", "front [m]"});
  for (int k = 0; k <= 10; ++k) s.add_row({0.1 * k, std::exp(-0.1 * k), 1.0 / (k + 3)});
  s.flush();
  // The file is complete on disk: header plus one line per row, no temporary left.
  const std::string text = read_text(path);
  EXPECT_EQ(text.substr(0, text.find('\n')), "time [s],energy [J],front [m]");
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 12);
  EXPECT_FALSE(fs::exists(temporary_name(path)));

  TimeSeries resumed(path, {"time [s]", "energy [J]", "front [m]"});
  resumed.add_row({99, 99, 99});  // resume replaces whatever the series held
  resumed.resume(0.5);
  // 0.1 * 5 is 0.5 exactly; rows 0..5 have times <= 0.5.
  ASSERT_EQ(resumed.n_rows(), 6u);
  for (int k = 0; k <= 5; ++k) {
    const auto& row = resumed.rows()[k];
    ASSERT_EQ(row.size(), 3u);
    // Values are written with 10 significant digits: relative rounding at most 5e-10.
    EXPECT_NEAR(row[0], 0.1 * k, 5e-10 * 0.1 * k);
    EXPECT_NEAR(row[1], std::exp(-0.1 * k), 5e-10 * std::exp(-0.1 * k));
    EXPECT_NEAR(row[2], 1.0 / (k + 3), 5e-10 / (k + 3));
  }
  // Continuing and flushing again gives the old rows up to the restart, then the new ones.
  resumed.add_row({0.55, 1, 1});
  resumed.flush();
  TimeSeries again(path, {"time [s]", "energy [J]", "front [m]"});
  again.resume(1e9);
  ASSERT_EQ(again.n_rows(), 7u);
  EXPECT_EQ(again.rows().back()[0], 0.55);
}

TEST(TimeSeries, RowAtTheRestartTimeSurvivesRounding) {
  // A row written at exactly the checkpoint time must be kept by resume(that time), even when
  // the printed time rounds up: 0.123456789087 prints as 0.1234567891 with 10 digits.
  const std::string path = test_dir() + "/summary.csv";
  const double t_checkpoint = 0.123456789087;
  TimeSeries s(path, {"time [s]", "value"});
  s.add_row({0.05, 1});
  s.add_row({t_checkpoint, 2});
  s.add_row({0.2, 3});
  s.flush();
  TimeSeries r(path, {"time [s]", "value"});
  r.resume(t_checkpoint);
  ASSERT_EQ(r.n_rows(), 2u);
  EXPECT_EQ(r.rows()[1][1], 2);
}

TEST(TimeSeries, InactiveOrMissingFile) {
  TimeSeries inactive;
  EXPECT_FALSE(inactive.active());
  inactive.add_row({1, 2});
  inactive.flush();  // writes nothing, throws nothing
  const std::string path = test_dir() + "/never_written.csv";
  TimeSeries s(path, {"time [s]"});
  EXPECT_TRUE(s.active());
  s.resume(1.0);  // a restart before the first flush: no rows, no error
  EXPECT_EQ(s.n_rows(), 0u);
  EXPECT_FALSE(fs::exists(path));
}

// ---------------------------------------------------------------------------------------------
// VTK

namespace {
vtkSmartPointer<vtkPolyData> read_vtp(const std::string& path) {
  auto reader = vtkSmartPointer<vtkXMLPolyDataReader>::New();
  reader->SetFileName(path.c_str());
  reader->Update();
  return reader->GetOutput();
}
}  // namespace

TEST(VtkWriter, PolyDataReadsBackThroughVtk) {
  for (int dim : {2, 3}) {
    const std::string path = test_dir() + "/particles_" + std::to_string(dim) + ".vtp";
    const std::size_t n = 7;
    std::vector<double> x(n * dim), p(n), v(n * dim);
    std::vector<std::int32_t> id(n);
    for (std::size_t i = 0; i < n; ++i) {
      for (int d = 0; d < dim; ++d) {
        x[dim * i + d] = 0.1 * i + d + 1.0 / 3.0;
        v[dim * i + d] = -0.5 * i + 10 * d;
      }
      p[i] = 1000.0 * i + 0.125;
      id[i] = static_cast<std::int32_t>(100 + i);
    }
    write_vtp(path, dim, n, x.data(),
              {{"pressure [Pa]", 1, p.data(), nullptr},
               {"velocity [m/s]", dim, v.data(), nullptr},
               {"id [-]", 1, nullptr, id.data()}});
    ASSERT_TRUE(fs::exists(path));
    EXPECT_FALSE(fs::exists(temporary_name(path)));

    const auto poly = read_vtp(path);
    ASSERT_EQ(poly->GetNumberOfPoints(), static_cast<vtkIdType>(n));
    EXPECT_EQ(poly->GetNumberOfVerts(), static_cast<vtkIdType>(n));
    auto* pressure = poly->GetPointData()->GetArray("pressure [Pa]");
    auto* velocity = poly->GetPointData()->GetArray("velocity [m/s]");
    auto* ids = poly->GetPointData()->GetArray("id [-]");
    ASSERT_NE(pressure, nullptr);
    ASSERT_NE(velocity, nullptr);
    ASSERT_NE(ids, nullptr);
    EXPECT_EQ(pressure->GetNumberOfComponents(), 1);
    EXPECT_EQ(velocity->GetNumberOfComponents(), 3);  // 2D vectors are padded to 3 components
    for (std::size_t i = 0; i < n; ++i) {
      double point[3];
      poly->GetPoint(static_cast<vtkIdType>(i), point);
      // Binary doubles: the values come back bit for bit.
      for (int d = 0; d < 3; ++d) EXPECT_EQ(point[d], d < dim ? x[dim * i + d] : 0.0);
      EXPECT_EQ(pressure->GetComponent(static_cast<vtkIdType>(i), 0), p[i]);
      for (int d = 0; d < 3; ++d)
        EXPECT_EQ(velocity->GetComponent(static_cast<vtkIdType>(i), d),
                  d < dim ? v[dim * i + d] : 0.0);
      EXPECT_EQ(ids->GetComponent(static_cast<vtkIdType>(i), 0), id[i]);
    }
  }
}

TEST(VtkWriter, EmptyPointSetIsAValidFile) {
  const std::string path = test_dir() + "/empty.vtp";
  write_vtp(path, 2, 0, nullptr, {{"pressure [Pa]", 1, nullptr, nullptr}});
  EXPECT_EQ(read_vtp(path)->GetNumberOfPoints(), 0);
}

// ---------------------------------------------------------------------------------------------
// A full disk: the temporary of a write is a link to /dev/full, which fails every write with
// ENOSPC. The error names the file and the reason on one line, the file written before is intact
// and no temporary is left behind.

static bool no_entry(const std::string& path) { return !fs::exists(fs::symlink_status(path)); }

TEST(FullDisk, AnAtomicWriteKeepsTheEarlierFileAndLeavesNoTemporary) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  const std::string path = test_dir() + "/run.json";
  write_file_atomically(path, "complete\n");
  fs::create_symlink("/dev/full", temporary_name(path));
  try {
    write_file_atomically(path, std::string(1 << 16, 'x'));
    ADD_FAILURE() << "a write to a full disk did not fail";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(path), std::string::npos) << m;
    EXPECT_NE(m.find("No space left on device"), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
  ASSERT_FALSE(fs::is_symlink(path)) << "the file was replaced by its failed temporary";
  EXPECT_EQ(read_text(path), "complete\n");
  EXPECT_TRUE(no_entry(temporary_name(path)));
}

TEST(FullDisk, AParticleFileKeepsTheEarlierFileAndLeavesNoTemporary) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  const std::string path = test_dir() + "/particles.vtp";
  const std::vector<double> x(3 * 2000, 0.5), p(2000, 1.0);
  write_vtp(path, 3, 2000, x.data(), {{"pressure [Pa]", 1, p.data(), nullptr}});
  const std::string before = read_text(path);
  fs::create_symlink("/dev/full", temporary_name(path));
  try {
    write_vtp(path, 3, 2000, x.data(), {{"pressure [Pa]", 1, p.data(), nullptr}});
    ADD_FAILURE() << "a write to a full disk did not fail";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(path), std::string::npos) << m;
    EXPECT_NE(m.find("No space left on device"), std::string::npos) << m;
  }
  ASSERT_FALSE(fs::is_symlink(path)) << "the file was replaced by its failed temporary";
  EXPECT_EQ(read_text(path), before);
  EXPECT_TRUE(no_entry(temporary_name(path)));
}

TEST(PvdCollection, WriteReadTruncate) {
  const std::string dir = test_dir();
  const std::string path = dir + "/sph.pvd";
  PvdCollection pvd;
  pvd.add(0.0, "particles_000000.vtp");
  pvd.add(0.5, "particles_000001.vtp");
  pvd.add(1.0, "particles_000002.vtp");
  pvd.write(path);
  EXPECT_FALSE(fs::exists(temporary_name(path)));
  const std::string text = read_text(path);
  EXPECT_EQ(text.rfind("<?xml", 0), 0u);
  EXPECT_NE(text.find("type=\"Collection\""), std::string::npos);
  const auto first = text.find("particles_000000.vtp");
  const auto last = text.find("particles_000002.vtp");
  ASSERT_NE(first, std::string::npos);
  ASSERT_NE(last, std::string::npos);
  EXPECT_LT(first, last);

  PvdCollection back;
  back.read(path);
  EXPECT_EQ(back.size(), 3u);
  back.truncate_after(0.5);  // keeps times <= 0.5
  EXPECT_EQ(back.size(), 2u);
  back.write(path);
  PvdCollection again;
  again.read(path);
  EXPECT_EQ(again.size(), 2u);
  EXPECT_EQ(read_text(path).find("particles_000002.vtp"), std::string::npos);
  again.truncate_after(-1);
  EXPECT_EQ(again.size(), 0u);

  PvdCollection missing;
  missing.add(1, "x.vtp");
  missing.read(dir + "/missing.pvd");  // a missing file reads as empty
  EXPECT_EQ(missing.size(), 0u);
}

TEST(PvdCollection, TimesSurviveWriteAndRead) {
  // On restart the stage reads the collection back and drops the entries at or after the time
  // it writes next (truncate_after(t - 1e-15)); that needs the times back as they were written.
  const std::string path = test_dir() + "/sph.pvd";
  const double t = 0.123456789012345;  // more digits than a 12-digit print keeps
  PvdCollection pvd;
  pvd.add(t, "particles_000001.vtp");
  pvd.write(path);
  PvdCollection back;
  back.read(path);
  back.truncate_after(t);
  EXPECT_EQ(back.size(), 1u) << "time read back above the time written";
  back.truncate_after(t - 1e-15);
  EXPECT_EQ(back.size(), 0u) << "time read back more than 1e-15 s below the time written";
}
