# The grounding service. The oracle backend needs no secrets; for a VLM, switch the args to
# --backend vlm and mount the API key (docs/deploy.md).
apiVersion: apps/v1
kind: Deployment
metadata:
  name: symbolizer-grounder
  namespace: symbolizer
  labels: {app.kubernetes.io/name: symbolizer-grounder, app.kubernetes.io/part-of: symbolizer}
spec:
  replicas: 1
  selector:
    matchLabels: {app.kubernetes.io/name: symbolizer-grounder}
  template:
    metadata:
      labels: {app.kubernetes.io/name: symbolizer-grounder, app.kubernetes.io/part-of: symbolizer}
      annotations:
        prometheus.io/scrape: "true"
        prometheus.io/port: "9093"
        prometheus.io/path: /metrics
    spec:
      terminationGracePeriodSeconds: 30
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
      containers:
        - name: grounder
          image: symbolizer:latest
          imagePullPolicy: IfNotPresent
          command: ["symbolizer-grounder"]
          args: ["--listen", "0.0.0.0:50053", "--backend", "oracle",
                 "--metrics_listen", "0.0.0.0:9093",
                 "--shutdown_grace_seconds", "20"]
          ports:
            - {name: grpc, containerPort: 50053, protocol: TCP}
            - {name: metrics, containerPort: 9093, protocol: TCP}
          readinessProbe:
            grpc: {port: 50053, service: symbolizer.v1.GroundingService}
            initialDelaySeconds: 2
            periodSeconds: 5
          livenessProbe:
            grpc: {port: 50053}
            initialDelaySeconds: 10
            periodSeconds: 10
            failureThreshold: 3
          resources:
            requests: {cpu: 250m, memory: 128Mi}
            limits: {cpu: "1", memory: 512Mi}
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities: {drop: ["ALL"]}
          volumeMounts:
            - {name: tmp, mountPath: /tmp}
      volumes:
        - {name: tmp, emptyDir: {}}
---
apiVersion: v1
kind: Service
metadata:
  name: symbolizer-grounder
  namespace: symbolizer
  labels: {app.kubernetes.io/name: symbolizer-grounder, app.kubernetes.io/part-of: symbolizer}
spec:
  selector: {app.kubernetes.io/name: symbolizer-grounder}
  ports:
    - {name: grpc, port: 50053, targetPort: grpc, protocol: TCP}
