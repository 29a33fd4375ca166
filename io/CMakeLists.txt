# io: CSV formats of the bench's files (gnss.csv, gnss_errors.csv); core only.
adt_add_library(io
  SOURCES gnss_csv.cc rtklib_pos.cc
  PUBLIC_DEPS adt::core)
