# The paper's static test: the truck stands still in open sky for 5 minutes (Table 1).
name: static
description: "Static test after Suzuki et al. (2024), Table 1: 5 minutes standing, open sky"
seed: 1
duration_sec: 300
route:
  kind: static
  heading_deg: 30
output:
  table: static
