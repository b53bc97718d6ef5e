#include "core/vtk_writer.h"

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkErrorCode.h>
#include <vtkIntArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkTypeInt32Array.h>
#include <vtkXMLPolyDataWriter.h>

#include <fstream>
#include <iomanip>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "core/files.h"

namespace geohazard::core {

void write_vtp(const std::string& path, int dim, std::size_t n_points, const double* positions,
               const std::vector<PointField>& fields, const std::uint32_t* index) {
  auto at = [index](std::size_t k) { return index ? static_cast<std::size_t>(index[k]) : k; };
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(n_points));
  for (std::size_t k = 0; k < n_points; ++k) {
    const std::size_t i = at(k);
    double p[3] = {positions[dim * i], positions[dim * i + 1], dim == 3 ? positions[dim * i + 2] : 0.};
    points->SetPoint(static_cast<vtkIdType>(k), p);
  }
  // One vertex cell per point, in 32-bit storage (the points are numbered below 2^31).
  auto offsets = vtkSmartPointer<vtkTypeInt32Array>::New();
  auto connectivity = vtkSmartPointer<vtkTypeInt32Array>::New();
  offsets->SetNumberOfValues(static_cast<vtkIdType>(n_points + 1));
  connectivity->SetNumberOfValues(static_cast<vtkIdType>(n_points));
  for (std::size_t k = 0; k <= n_points; ++k) offsets->SetValue(static_cast<vtkIdType>(k), static_cast<int>(k));
  for (std::size_t k = 0; k < n_points; ++k)
    connectivity->SetValue(static_cast<vtkIdType>(k), static_cast<int>(k));
  auto vertices = vtkSmartPointer<vtkCellArray>::New();
  vertices->SetData(offsets, connectivity);
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(points);
  poly->SetVerts(vertices);

  for (const auto& f : fields) {
    const int nc = f.n_components;
    // ParaView shows 2D vectors best as 3-component arrays with a zero third component.
    const int out_nc = (nc == 2) ? 3 : nc;
    vtkSmartPointer<vtkDataArray> array;
    if (f.int_data != nullptr) {
      auto a = vtkSmartPointer<vtkIntArray>::New();
      a->SetNumberOfComponents(out_nc);
      a->SetNumberOfTuples(static_cast<vtkIdType>(n_points));
      for (std::size_t k = 0; k < n_points; ++k)
        for (int c = 0; c < out_nc; ++c)
          a->SetValue(static_cast<vtkIdType>(k * out_nc + c), c < nc ? f.int_data[at(k) * nc + c] : 0);
      array = a;
    } else {
      auto a = vtkSmartPointer<vtkDoubleArray>::New();
      a->SetNumberOfComponents(out_nc);
      a->SetNumberOfTuples(static_cast<vtkIdType>(n_points));
      for (std::size_t k = 0; k < n_points; ++k)
        for (int c = 0; c < out_nc; ++c)
          a->SetValue(static_cast<vtkIdType>(k * out_nc + c), c < nc ? f.real_data[at(k) * nc + c] : 0.);
      array = a;
    }
    array->SetName(f.name.c_str());
    poly->GetPointData()->AddArray(array);
  }

  // VTK encodes the file into memory, and the one atomic write of core/files.cc puts it on
  // disk: VTK's own file output does not notice a full disk, and its report of a failure is a
  // block of lines naming its sources (the error below is one line, with VTK's error code).
  auto writer = vtkSmartPointer<vtkXMLPolyDataWriter>::New();
  writer->GlobalWarningDisplayOff();
  writer->WriteToOutputStringOn();
  writer->SetInputData(poly);
  writer->SetDataModeToAppended();
  writer->EncodeAppendedDataOff();
  writer->SetCompressorTypeToZLib();
  if (writer->Write() != 1)
    throw std::runtime_error("VTK could not encode " + path + " (" +
                             vtkErrorCode::GetStringFromErrorCode(writer->GetErrorCode()) + ")");
  write_file_atomically(path, writer->GetOutputString());
}

void PvdCollection::add(double time, const std::string& relative_file) {
  entries_.emplace_back(time, relative_file);
}

void PvdCollection::truncate_after(double time) {
  while (!entries_.empty() && entries_.back().first > time) entries_.pop_back();
}

void PvdCollection::write(const std::string& path) const {
  std::ostringstream out;
  out << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      << "  <Collection>\n";
  // 17 digits: read() gets the times back exactly, so truncate_after() on restart drops exactly
  // the entries it should.
  for (const auto& [t, file] : entries_)
    out << "    <DataSet timestep=\"" << std::setprecision(17) << t
        << "\" group=\"\" part=\"0\" file=\"" << file << "\"/>\n";
  out << "  </Collection>\n</VTKFile>\n";
  write_file_atomically(path, out.str());
}

void PvdCollection::read(const std::string& path) {
  entries_.clear();
  std::ifstream in(path);
  if (!in) return;
  const std::regex line_re("timestep=\"([^\"]+)\".*file=\"([^\"]+)\"");
  std::string line;
  std::smatch m;
  while (std::getline(in, line))
    if (std::regex_search(line, m, line_re)) entries_.emplace_back(std::stod(m[1]), m[2]);
}

}  // namespace geohazard::core
