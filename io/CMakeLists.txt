# io: CSV formats of the bench's files (gnss.csv, gnss_errors.csv); core only.
