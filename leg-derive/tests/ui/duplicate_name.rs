// A spec with a duplicate name error: the macro reports it with the YAML file, line and column.
leg_derive::leg_kernel!(spec = "../../../../leg-derive/tests/ui/specs/duplicate_name.yaml");

fn main() {}
