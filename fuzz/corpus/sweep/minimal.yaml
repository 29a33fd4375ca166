base: base.yaml
set: {estimator: {methods: [{name: a}]}}
