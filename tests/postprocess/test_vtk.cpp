// The VTK reader agrees with the text reader; the VTK writer's files read back; real LIGGGHTS output.
#include "analysis.h"
#include "dump_text.h"
#include "dump_vtk.h"
#include "synthetic.h"
#include "test_util.h"
#include "vtk_output.h"

#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataWriter.h>
#include <vtkTypeInt64Array.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLPolyDataWriter.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <utility>
#include <vector>

namespace sinter::test {
namespace {

const std::string kData = SINTER_TEST_DATA;

// Writes `data` to `path`: a binary legacy file for .vtk, XML otherwise.
void write_polydata(vtkPolyData *data, const std::string &path) {
  if (path.substr(path.size() - 4) == ".vtk") {
    vtkNew<vtkPolyDataWriter> writer;
    writer->SetFileName(path.c_str());
    writer->SetInputData(data);
    writer->SetFileTypeToBinary();
    writer->Write();
  } else {
    vtkNew<vtkXMLPolyDataWriter> writer;
    writer->SetFileName(path.c_str());
    writer->SetInputData(data);
    writer->Write();
  }
}

// Writes the frame the way LIGGGHTS' dump custom/vtk does: points plus id, type, radius point arrays.
void write_vtk(const Frame &f, const std::string &path, const char *radius_name = "radius") {
  vtkNew<vtkPolyData> data;
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  for (std::size_t i = 0; i < f.size(); ++i)
    points->InsertNextPoint(f.x[i], f.y[i], f.z[i]);
  data->SetPoints(points);
  vtkNew<vtkIntArray> id, type;
  vtkNew<vtkDoubleArray> radius;
  id->SetName("id");
  type->SetName("type");
  radius->SetName(radius_name);
  for (std::size_t i = 0; i < f.size(); ++i) {
    id->InsertNextValue(static_cast<int>(f.id[i]));
    type->InsertNextValue(f.type[i]);
    radius->InsertNextValue(radius_name == std::string("diameter") ? 2 * f.radius[i] : f.radius[i]);
  }
  data->GetPointData()->AddArray(id);
  data->GetPointData()->AddArray(type);
  data->GetPointData()->AddArray(radius);
  write_polydata(data, path);
}

TEST(VtkReader, AgreesWithTheTextReaderOnTheSameFrames) {
  const auto dir = scratch_dir();
  Frame f = lattice_frame(300, 2, 1.1, 21);
  f.box.reset();
  f.step = 2500;
  write_file(dir / "run.dump", dump_text({f}, {"id", "type", "x", "y", "z", "radius"}));
  const Frame text = read_text_file(dir / "run.dump").at(0);
  for (const char *name : {"run_2500.vtp", "run_2500.vtk"}) {
    write_vtk(f, (dir / name).string());
    Frame v;
    read_vtk_frame((dir / name).string(), v);
    EXPECT_EQ(v.step, 2500) << name;
    EXPECT_FALSE(v.box.has_value());
    expect_same_particles(v, text, 0);
  }
  write_vtk(f, (dir / "d7.vtp").string(), "diameter");
  Frame v;
  read_vtk_frame((dir / "d7.vtp").string(), v);
  EXPECT_EQ(v.step, 7);
  expect_same_particles(v, text, 1e-15);
}

TEST(VtkReader, ReadsEverySectionOfALegacyFile) {
  // Legacy files may hold each point array in a SCALARS section of its own (VTK reads only the first
  // of each kind unless told otherwise); the arrays in either order, and a FIELD section after them.
  const auto dir = scratch_dir();
  const std::string points = "# vtk DataFile Version 2.0\nsections\nASCII\nDATASET POLYDATA\nPOINTS 3 float\n"
                             "0 0 0\n1.5 0 0\n0 2 0\nPOINT_DATA 3\n";
  const std::string ids = "SCALARS id int 1\nLOOKUP_TABLE default\n7 8 9\n";
  const std::string radii = "SCALARS radius float 1\nLOOKUP_TABLE default\n0.5 0.75 1\n";
  const std::string types = "FIELD FieldData 1\ntype 1 3 int\n2 1 2\n";
  int k = 0;
  for (const std::string &body : {ids + radii + types, radii + ids + types}) {
    const std::string path = (dir / ("sections_" + std::to_string(10 + k++) + ".vtk")).string();
    write_file(path, points + body);
    Frame v;
    read_vtk_frame(path, v);
    EXPECT_EQ(plain(v.id), (std::vector<std::int64_t>{7, 8, 9})) << path;
    EXPECT_EQ(plain(v.radius), (std::vector<double>{0.5, 0.75, 1})) << path;
    EXPECT_EQ(plain(v.type), (std::vector<int>{2, 1, 2})) << path;
    EXPECT_EQ(plain(v.x), (std::vector<double>{0, 1.5, 0})) << path;
    EXPECT_EQ(plain(v.y), (std::vector<double>{0, 0, 2})) << path;
  }
}

TEST(VtkReader, ReadsInt64IdsExactly) {
  // Ids above 2^53 (up to 2^63 - 1) in an Int64 array, as sinter-post --vtk writes them: read as
  // integers, not rounded through a double to their neighbours' (found by adversarial testing).
  const auto dir = scratch_dir();
  const std::int64_t ids[3] = {(std::int64_t{1} << 60) + 1, (std::int64_t{1} << 60) + 2,
                               std::numeric_limits<std::int64_t>::max()};
  vtkNew<vtkPolyData> data;
  vtkNew<vtkPoints> points;
  vtkNew<vtkTypeInt64Array> id;
  vtkNew<vtkDoubleArray> radius;
  id->SetName("id");
  radius->SetName("radius");
  for (int k = 0; k < 3; ++k) {
    points->InsertNextPoint(k, 0, 0);
    id->InsertNextValue(ids[k]);
    radius->InsertNextValue(0.5);
  }
  data->SetPoints(points);
  data->GetPointData()->AddArray(id);
  data->GetPointData()->AddArray(radius);
  for (const std::string name : {"big_1.vtp", "big_1.vtk"}) {
    const std::string path = (dir / name).string();
    write_polydata(data, path);
    Frame f;
    read_vtk_frame(path, f);
    ASSERT_EQ(f.size(), 3u) << name;
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(f.id[k], ids[k]) << name;
  }
}

TEST(VtkReader, ErrorsNameTheFile) {
  const auto dir = scratch_dir();
  auto vtk_error = [](const std::string &path) {
    return error_of([&] {
      Frame g;
      read_vtk_frame(path, g);
    });
  };
  Frame f = lattice_frame(8, 2, 1, 21);
  const std::string none = (dir / "missing_1.vtp").string();
  EXPECT_EQ(vtk_error(none), none + ": cannot open");
  const std::string no_radius = (dir / "r_1.vtp").string();
  write_vtk(f, no_radius, "mass");
  EXPECT_EQ(vtk_error(no_radius), no_radius + ": no point array 'radius' or 'diameter'");
  const std::string no_step = (dir / "frame.vtp").string();
  write_vtk(f, no_step);
  EXPECT_EQ(vtk_error(no_step), no_step + ": no step number in the file name (LIGGGHTS writes it for '*')");
  const std::string garbage = (dir / "bad_3.vtp").string();
  write_file(garbage, "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\"><PolyData><Piece NumberOf");
  EXPECT_NE(vtk_error(garbage).find(garbage + ": "), std::string::npos);
  const std::string empty = (dir / "empty_5.vtp").string();
  write_file(empty, "");
  EXPECT_EQ(vtk_error(empty), empty + ": empty file, not a VTK frame");
  const std::string empty_legacy = (dir / "empty_6.vtk").string();
  write_file(empty_legacy, "");
  EXPECT_EQ(vtk_error(empty_legacy), empty_legacy + ": empty file, not a VTK frame");
  // A cut file: the reader's own message (it was "no point array 'id'").
  write_vtk(f, (dir / "whole_7.vtp").string());
  const std::string whole = read_file(dir / "whole_7.vtp");
  const std::string cut = (dir / "cut_7.vtp").string();
  write_file(cut, whole.substr(0, whole.size() - 200));
  EXPECT_EQ(vtk_error(cut).find(cut + ": "), 0u);
  EXPECT_EQ(vtk_error(cut).find("no point array"), std::string::npos) << vtk_error(cut);
  const std::string legacy_garbage = (dir / "bad_4.vtk").string();
  write_file(legacy_garbage, "# vtk DataFile Version 5.1\nx\nASCII\nDATASET POLYDATA\nPOINTS 3 float\n1 2\n");
  EXPECT_NE(vtk_error(legacy_garbage).find(legacy_garbage + ": "), std::string::npos);
  // A .vtp file of two points, (0, 0, 0) and (x, 1, 2), with point arrays of the given names, numbers of
  // components and values.
  struct Array {
    const char *name;
    int components;
    std::vector<double> values;
  };
  const auto two_points = [&](const std::string &name, double x, const std::vector<Array> &arrays) {
    vtkNew<vtkPolyData> data;
    vtkNew<vtkPoints> points;
    points->SetDataTypeToDouble();
    points->InsertNextPoint(0, 0, 0);
    points->InsertNextPoint(x, 1, 2);
    data->SetPoints(points);
    for (const Array &a : arrays) {
      vtkNew<vtkDoubleArray> array;
      array->SetName(a.name);
      array->SetNumberOfComponents(a.components);
      for (const double v : a.values)
        array->InsertNextValue(v);
      data->GetPointData()->AddArray(array);
    }
    const std::string path = (dir / name).string();
    write_polydata(data, path);
    return path;
  };
  // A bad value of the second point names the point, the value and what is accepted.
  const auto with_point = [&](const std::string &name, double x, double id, double type, double radius,
                              const char *radius_name = "radius") {
    return two_points(name, x, {{"id", 1, {1, id}}, {"type", 1, {1, type}}, {radius_name, 1, {1, radius}}});
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::string bad_x = with_point("x_1.vtp", nan, 2, 1, 1);
  EXPECT_EQ(vtk_error(bad_x), bad_x + ": point 1: position (nan, 1, 2) is out of range (accepted: each "
                                      "coordinate a number from -1e50 to 1e50)");
  const std::string far_x = with_point("far_1.vtp", -2e50, 2, 1, 1);
  EXPECT_EQ(vtk_error(far_x),
            far_x + ": point 1: position (-2e+50, 1, 2) is out of range (accepted: each coordinate a "
                    "number from -1e50 to 1e50)");
  const std::string bad_id = with_point("id_1.vtp", 0, 2.5, 1, 1);
  EXPECT_EQ(vtk_error(bad_id), bad_id + ": point 1: id 2.5 is not an integer of magnitude below 9e18");
  const std::string bad_type = with_point("t_1.vtp", 0, 2, 1e10, 1);
  EXPECT_EQ(vtk_error(bad_type), bad_type + ": point 1: type 1e+10 is not an integer of magnitude below 2e9");
  const std::string bad_radius = with_point("r_2.vtp", 0, 2, 1, -0.5);
  EXPECT_EQ(vtk_error(bad_radius),
            bad_radius + ": point 1: radius -0.5 is out of range (accepted: a number from 1e-50 to 1e50)");
  const std::string tiny_radius = with_point("tiny_2.vtp", 0, 2, 1, 9e-51);
  EXPECT_EQ(vtk_error(tiny_radius),
            tiny_radius + ": point 1: radius 9e-51 is out of range (accepted: a number from 1e-50 to 1e50)");
  const std::string bad_diameter = with_point("d_1.vtp", 0, 2, 1, 0, "diameter");
  EXPECT_EQ(vtk_error(bad_diameter),
            bad_diameter + ": point 1: diameter 0 is out of range (accepted: a number from 1e-50 to 1e50)");
  // Arrays missing or not one value per point, and a step too large for the file name.
  const std::string no_id = two_points("n_1.vtp", 1, {{"ids", 1, {1, 2}}, {"radius", 1, {1, 1}}});
  EXPECT_EQ(vtk_error(no_id), no_id + ": no point array 'id'");
  const std::string vector_radius =
      two_points("v_1.vtp", 1, {{"id", 1, {1, 2}}, {"radius", 3, {1, 1, 1, 1, 1, 1}}});
  EXPECT_EQ(vtk_error(vector_radius), vector_radius + ": point array 'radius' must have one value per point");
  const std::string huge_step =
      two_points("s_99999999999999999999.vtp", 1, {{"id", 1, {1, 2}}, {"radius", 1, {1, 1}}});
  EXPECT_EQ(vtk_error(huge_step), huge_step + ": step number in the file name is out of range");
  // LIGGGHTS writes the box as a rectilinear grid next to the frames: not a frame.
  const std::string box = kData + "/liggghts_periodic_boundingBox_1500.vtk";
  EXPECT_EQ(
      vtk_error(box),
      box + ": not a VTK point data set (vtkRectilinearGrid); LIGGGHTS bounding-box files are not frames");
  // The same grid as an XML .vtr file, as LIGGGHTS' custom/vtk writes it for XML frames.
  const std::string xml_box = (dir / "run_boundingBox_1500.vtr").string();
  write_file(xml_box,
             "<?xml version=\"1.0\"?>\n<VTKFile type=\"RectilinearGrid\" version=\"0.1\">\n"
             "<RectilinearGrid WholeExtent=\"0 1 0 1 0 1\"><Piece Extent=\"0 1 0 1 0 1\"><Coordinates>\n"
             "<DataArray type=\"Float32\" format=\"ascii\">0 1</DataArray>\n"
             "<DataArray type=\"Float32\" format=\"ascii\">0 1</DataArray>\n"
             "<DataArray type=\"Float32\" format=\"ascii\">0 1</DataArray>\n"
             "</Coordinates></Piece></RectilinearGrid>\n</VTKFile>\n");
  EXPECT_TRUE(is_vtk_file(xml_box));
  EXPECT_EQ(
      vtk_error(xml_box),
      xml_box +
          ": not a VTK point data set (vtkRectilinearGrid); LIGGGHTS bounding-box files are not frames");
}

TEST(RealLiggghts, TextDumpCoordinationEqualsLiggghtsContactAtom) {
  // The dump's c_contacts column is LIGGGHTS' compute contact/atom: overlapping neighbours.
  const std::string path = kData + "/liggghts_periodic.dump";
  const auto frames = read_text_file(path);
  ASSERT_EQ(frames.size(), 4u);
  std::ifstream in(path);
  std::vector<double> liggghts;
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("ITEM: ATOMS", 0) == 0) {
      double sum = 0;
      for (std::size_t i = 0; i < 125; ++i) {
        std::getline(in, line);
        line = line.substr(0, line.find_last_not_of(' ') + 1); // LIGGGHTS ends lines with a space
        sum += std::stod(line.substr(line.find_last_of(' ') + 1));
      }
      liggghts.push_back(sum / 125);
    }
  ASSERT_EQ(liggghts.size(), 4u);
  EXPECT_TRUE(frames[0].box->all_periodic());
  AnalysisOptions options;
  options.volume = VolumeMethod::Box;
  Analysis a(frames[0], options);
  StepTimes times;
  int crossed = 0;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const FrameMetrics m = a.analyse(frames[k], nullptr, times);
    EXPECT_NEAR(m.coordination_mean, liggghts[k], 1e-12) << "step " << m.step;
    EXPECT_EQ(m.densification, 0); // fixed periodic box
    for (std::size_t i = 0; i < frames[k].size(); ++i)
      crossed += frames[k].x[i] < frames[k].box->lo[0] || frames[k].x[i] >= frames[k].box->hi[0];
  }
  EXPECT_GT(crossed, 0); // image flags were used
}

TEST(RealLiggghts, VtkFramesHoldTheTextDumpsWrappedPositions) {
  const auto frames = read_text_file(kData + "/liggghts_periodic.dump");
  for (const auto &[index, name] :
       {std::pair{0, "liggghts_periodic_0.vtp"}, {3, "liggghts_periodic_1500.vtp"}}) {
    Frame v;
    read_vtk_frame(kData + "/" + name, v);
    Frame wrapped = frames[index];
    const Box &b = *wrapped.box;
    for (std::size_t i = 0; i < wrapped.size(); ++i) {
      wrapped.x[i] -= std::floor((wrapped.x[i] - b.lo[0]) / b.length(0)) * b.length(0);
      wrapped.y[i] -= std::floor((wrapped.y[i] - b.lo[1]) / b.length(1)) * b.length(1);
      wrapped.z[i] -= std::floor((wrapped.z[i] - b.lo[2]) / b.length(2)) * b.length(2);
    }
    EXPECT_EQ(v.step, wrapped.step);
    // The text has 6 significant digits (+-5e-9 m at 2e-3 m), the .vtp Float32 points (+-1.2e-10 m); the
    // .vtp is in LIGGGHTS' internal order.
    expect_same_particles(sorted_by_id(v), wrapped, 5.2e-9);
  }
}

TEST(VtkWriter, FramesAndCollectionReadBack) {
  const auto dir = scratch_dir();
  const Frame first = lattice_frame(64, 1.9, 1, 5);
  const double centre[3] = {0, 0, 0};
  const Frame later = shrunk(first, 0.95, centre, 40);
  AnalysisOptions options;
  options.particle_fields = true;
  Analysis a(first, options);
  VtkSeriesWriter writer((dir / "out").string());
  ParticleFields fields;
  StepTimes times;
  for (const Frame *f : {&first, &later}) {
    a.analyse(*f, &fields, times);
    writer.write(f->step, 0.5 * static_cast<double>(f->step), fields);
  }
  writer.finish();
  const std::string pvd = read_file(dir / "out/sinter.pvd");
  EXPECT_NE(pvd.find("<DataSet timestep=\"0\" part=\"0\" file=\"sinter_0.vtp\"/>"), std::string::npos) << pvd;
  EXPECT_NE(pvd.find("<DataSet timestep=\"20\" part=\"0\" file=\"sinter_40.vtp\"/>"), std::string::npos)
      << pvd;

  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName((dir / "out/sinter_40.vtp").c_str());
  reader->Update();
  vtkPolyData *data = reader->GetOutput();
  ASSERT_EQ(data->GetNumberOfPoints(), 64);
  EXPECT_EQ(data->GetNumberOfVerts(), 64);
  for (const char *name :
       {"id", "type", "radius", "coordination", "displacement", "theta_deg", "distance_change"})
    EXPECT_NE(data->GetPointData()->GetArray(name), nullptr) << name;
  vtkDataArray *coordination = data->GetPointData()->GetArray("coordination");
  vtkDataArray *displacement = data->GetPointData()->GetArray("displacement");
  for (vtkIdType k = 0; k < 64; ++k) {
    EXPECT_EQ(coordination->GetTuple1(k), fields.coordination[k]);
    EXPECT_EQ(displacement->GetComponent(k, 0), fields.displacement[3 * k]);
    EXPECT_EQ(data->GetPoint(k)[0], later.x[k]);
  }
  // And the VTK reader takes sinter-post's own output as input.
  Frame again;
  read_vtk_frame((dir / "out/sinter_40.vtp").string(), again);
  expect_same_particles(again, later, 0);
}

} // namespace
} // namespace sinter::test
