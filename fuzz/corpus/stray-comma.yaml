- {id: a}
, {id: b}
