apiVersion: v1
kind: Namespace
metadata:
  name: symbolizer
  labels:
    app.kubernetes.io/part-of: symbolizer
