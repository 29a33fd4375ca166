# io: the bench's file formats (gnss.csv, gnss_errors.csv) and readers of receiver logs (RTKLIB
# .pos, NMEA 0183, u-blox UBX) with the importer that puts them on one GPST grid; core only.
adt_add_library(io
  SOURCES gnss_csv.cc importer.cc nmea.cc rtklib_pos.cc ubx.cc
  PUBLIC_DEPS adt::core)
