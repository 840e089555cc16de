// A spec with a definition cycle error: the macro reports it with the YAML file, line and column.
leg_derive::leg_kernel!(spec = "../../../../leg-derive/tests/ui/specs/definition_cycle.yaml");

fn main() {}
