// A spec with a malformed yaml error: the macro reports it with the YAML file, line and column.
leg_derive::leg_kernel!(spec = "../../../../leg-derive/tests/ui/specs/malformed_yaml.yaml");

fn main() {}
