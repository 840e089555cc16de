// A spec with a unknown symbol error: the macro reports it with the YAML file, line and column.
leg_derive::leg_kernel!(spec = "../../../../leg-derive/tests/ui/specs/unknown_symbol.yaml");

fn main() {}
