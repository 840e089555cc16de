// A spec with a many errors error: the macro reports it with the YAML file, line and column.
leg_derive::leg_kernel!(spec = "../../../../leg-derive/tests/ui/specs/many_errors.yaml");

fn main() {}
